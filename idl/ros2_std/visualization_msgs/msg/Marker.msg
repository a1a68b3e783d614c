# A shape for RViz's Marker display.
int32 ARROW=0
int32 CUBE=1
int32 SPHERE=2
int32 CYLINDER=3
int32 LINE_STRIP=4
int32 LINE_LIST=5
int32 CUBE_LIST=6
int32 SPHERE_LIST=7
int32 POINTS=8
int32 TEXT_VIEW_FACING=9
int32 MESH_RESOURCE=10
int32 TRIANGLE_LIST=11
int32 ARROW_STRIP=12

int32 ADD=0
int32 MODIFY=0
int32 DELETE=2
int32 DELETEALL=3

std_msgs/Header header
string ns                    # namespace: (ns, id) names the object
int32 id
int32 type
int32 action                 # 0 add/modify, 2 delete (ns, id), 3 delete all (of ns if given)
geometry_msgs/Pose pose      # in header.frame_id
geometry_msgs/Vector3 scale  # 1,1,1 = default (usually 1 m)
std_msgs/ColorRGBA color     # components in [0, 1]
builtin_interfaces/Duration lifetime  # 0 = forever
bool frame_locked
geometry_msgs/Point[] points
std_msgs/ColorRGBA[] colors
string texture_resource
sensor_msgs/CompressedImage texture
UVCoordinate[] uv_coordinates
string text
string mesh_resource
MeshFile mesh_file
bool mesh_use_embedded_materials
