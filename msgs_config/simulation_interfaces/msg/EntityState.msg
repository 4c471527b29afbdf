# An entity's ground-truth motion state.

std_msgs/Header header                  # reference frame (empty = world) and time
geometry_msgs/Pose pose                 # pose in that frame
geometry_msgs/Twist twist               # linear and angular velocity, observed in that frame
geometry_msgs/Accel acceleration        # linear and angular acceleration, same convention
