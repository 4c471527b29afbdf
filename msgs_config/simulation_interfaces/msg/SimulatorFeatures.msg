# What a simulator supports: the codes it lists in features.

uint8 SPAWNING                  = 0       # SpawnEntity
uint8 DELETING                  = 1       # DeleteEntity
uint8 NAMED_POSES               = 2       # GetNamedPoses
uint8 POSE_BOUNDS               = 3       # GetNamedPoseBounds
uint8 ENTITY_TAGS               = 4       # tags in EntityFilters
uint8 ENTITY_BOUNDS             = 5       # GetEntityBounds
uint8 ENTITY_BOUNDS_BOX         = 6       # bounds filters of TYPE_BOX
uint8 ENTITY_BOUNDS_CONVEX      = 7       # bounds filters of TYPE_CONVEX_HULL
uint8 ENTITY_CATEGORIES         = 8       # entity categories (EntityFilters, SetEntityInfo)
uint8 SPAWNING_RESOURCE_STRING  = 9       # SpawnEntity resource_string

uint8 ENTITY_STATE_GETTING      = 10      # GetEntityState
uint8 ENTITY_STATE_SETTING      = 11      # SetEntityState
uint8 ENTITY_INFO_GETTING       = 12      # GetEntityInfo
uint8 ENTITY_INFO_SETTING       = 13      # SetEntityInfo
uint8 SPAWNABLES                = 14      # GetSpawnables

uint8 SIMULATION_RESET          = 20      # ResetSimulation, in at least one scope
uint8 SIMULATION_RESET_TIME     = 21      # ResetSimulation SCOPE_TIME
uint8 SIMULATION_RESET_STATE    = 22      # ResetSimulation SCOPE_STATE
uint8 SIMULATION_RESET_SPAWNED  = 23      # ResetSimulation SCOPE_SPAWNED
uint8 SIMULATION_STATE_GETTING  = 24      # GetSimulationState
uint8 SIMULATION_STATE_SETTING  = 25      # SetSimulationState (STATE_PAUSED needs SIMULATION_STATE_PAUSE too)
uint8 SIMULATION_STATE_PAUSE    = 26      # SetSimulationState to STATE_PAUSED

uint8 STEP_SIMULATION_SINGLE    = 31      # StepSimulation with steps = 1
uint8 STEP_SIMULATION_MULTIPLE  = 32      # stepping more than one step (StepSimulation or SimulateSteps)
uint8 STEP_SIMULATION_ACTION    = 33      # the SimulateSteps action

uint8 WORLD_LOADING             = 40      # LoadWorld
uint8 WORLD_RESOURCE_STRING     = 41      # LoadWorld resource_string
uint8 WORLD_TAGS                = 42      # world tags and tag filters
uint8 WORLD_UNLOADING           = 43      # UnloadWorld
uint8 WORLD_INFO_GETTING        = 44      # GetCurrentWorld
uint8 AVAILABLE_WORLDS          = 45      # GetAvailableWorlds

uint16[] features                         # the supported codes from the list above

string[] spawn_formats                    # formats SpawnEntity accepts (sdf, urdf, usd, mjcf, native ones); may be empty
string custom_info                        # optional free text: documentation, versions, ...
