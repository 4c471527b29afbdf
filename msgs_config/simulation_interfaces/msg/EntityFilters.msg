# Filters for entity queries (GetEntities, GetEntitiesStates); all given filters apply together.

string filter                   # POSIX extended regular expression on entity names; empty matches all
EntityCategory[] categories     # keep entities of any of these categories; empty = no category filter
TagsFilter tags                 # keep entities whose tags match (feature ENTITY_TAGS)
Bounds bounds                   # keep entities overlapping these bounds, unless TYPE_EMPTY
