# Outcome of spawning one entity (SpawnEntities); codes as in SpawnEntity.srv.
uint8 NAME_NOT_UNIQUE       = 101       # the name is taken and allow_renaming is false
uint8 NAME_INVALID          = 102       # the name breaks the simulator's naming rules (or is empty, no renaming)
uint8 UNSUPPORTED_FORMAT    = 103       # the resource's format is not supported (see spawn_formats)
uint8 NO_RESOURCE           = 104       # neither uri nor resource_string given
uint8 NAMESPACE_INVALID     = 105       # the namespace is not a valid ROS namespace
uint8 RESOURCE_PARSE_ERROR  = 106       # the resource could not be parsed
uint8 MISSING_ASSETS        = 107       # an asset of the resource was not found
uint8 UNSUPPORTED_ASSETS    = 108       # an asset of the resource is not supported
uint8 INVALID_POSE          = 109       # initial_pose is invalid (bad quaternion, outside the world)

Result result
string entity_name                      # the unique name it was given
