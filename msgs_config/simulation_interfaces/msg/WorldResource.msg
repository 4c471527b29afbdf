# A world (scene, level): the environment the simulation happens in.

string name                 # not necessarily unique
Resource world_resource     # what LoadWorld loads
string description          # optional
string[] tags               # optional, e.g. "indoor", "warehouse"
