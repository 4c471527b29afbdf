# A simulation state, as set by SetSimulationState and reported by GetSimulationState.

uint8 STATE_STOPPED          = 0     # stopped: paused and reset; the usual state at launch
uint8 STATE_PLAYING          = 1     # running
uint8 STATE_PAUSED           = 2     # frozen, not reset
uint8 STATE_QUITTING         = 3     # the simulator is shutting down
uint8 STATE_NO_WORLD         = 4     # no world is loaded; cannot be played, paused or stopped
uint8 STATE_LOADING_WORLD    = 5     # a world is being loaded; cannot be played, paused or stopped

uint8 state
