# A region, relative to the pose it belongs to (an entity's top link, a named pose), REP 103 axes.
# Used to check that something fits, e.g. before spawning or when filtering entities.

# How to read points:
uint8 TYPE_EMPTY         = 0      # unbounded; points is empty
uint8 TYPE_BOX           = 1      # two points: opposite corners of an axis-aligned box
uint8 TYPE_CONVEX_HULL   = 2      # three or more points spanning a convex hull
uint8 TYPE_SPHERE        = 3      # points[0] is the centre, points[1].x the radius

uint8 type
geometry_msgs/Vector3[] points    # meaning given by type
