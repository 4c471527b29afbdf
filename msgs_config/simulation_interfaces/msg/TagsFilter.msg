# Filtering by tags.

string[] tags                # empty = no tag filter

uint8 FILTER_MODE_ANY    = 0 # match if any tag matches
uint8 FILTER_MODE_ALL    = 1 # match only if all tags match

uint8 filter_mode
