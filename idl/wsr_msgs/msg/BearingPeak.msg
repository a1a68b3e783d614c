# One peak of an AOA profile (a main multipath). Angles as in Bearing.
float64 azimuth_rad
float64 elevation_rad
float64 magnitude            # normalized profile value (max = 1)
