# One entity to spawn (SpawnEntities).

string name                             # name to give it; empty = from the resource, if it has one
bool allow_renaming                     # true: a taken or empty name is replaced by a generated one
Resource entity_resource                # what to spawn (see spawn_formats, SPAWNING_RESOURCE_STRING)
string entity_namespace                 # namespace for all its interfaces
geometry_msgs/PoseStamped initial_pose  # initial pose; frame empty = world; the stamp is ignored
