# Row-major 6x6 covariance of (x, y, z, rotation about x, about y, about z).
Pose pose
float64[36] covariance
