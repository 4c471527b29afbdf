# The broad kind of an entity; finer distinctions are made with tags.

uint8 CATEGORY_UNKNOWN        = 0    # not known, or no such entity
uint8 CATEGORY_OBJECT         = 1    # a generic object
uint8 CATEGORY_ROBOT          = 2    # robots of any kind, usually with ROS 2 interfaces
uint8 CATEGORY_HUMAN          = 3    # simulated people (often under special safety rules)
uint8 CATEGORY_DYNAMIC_OBJECT = 4    # moving things that are not robots: vehicles, animals, obstacles
uint8 CATEGORY_STATIC_OBJECT  = 5    # things that only move when SetEntityState moves them

uint8 category
