# Something that can be spawned while the simulation runs.

string uri                  # the resource (SDFormat, URDF, USD, MJCF, native prefab, ...), as SpawnEntity takes it
string description          # optional description for people
Bounds spawn_bounds         # optional bounds enclosing it
