# What an entity is.

EntityCategory category     # its broad kind
string description          # optional human-readable description
string[] tags               # optional tags for filtering
