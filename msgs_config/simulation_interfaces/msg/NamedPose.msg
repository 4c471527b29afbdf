# A pose the simulation offers under a name (e.g. a spawn point).

string name                 # unique name
string description          # for people, e.g. "next to the charger"
string[] tags               # optional purpose or fitting entity types
geometry_msgs/Pose pose     # relative to the world frame
