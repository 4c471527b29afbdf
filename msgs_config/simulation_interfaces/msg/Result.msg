# Outcome of a simulation interface call. Services may define their own codes above 100.

uint8 RESULT_FEATURE_UNSUPPORTED   = 0   # the simulator does not support this (see GetSimulatorFeatures)
uint8 RESULT_OK                    = 1
uint8 RESULT_NOT_FOUND             = 2   # nothing matches the input (e.g. no such entity)
uint8 RESULT_INCORRECT_STATE       = 3   # the simulator is in the wrong state for this call (e.g. not paused)
uint8 RESULT_OPERATION_FAILED      = 4   # supported and well-formed, but it failed: see error_message

uint8 result                             # one of the codes above, or a service's own code
string error_message                     # details, when there are any
