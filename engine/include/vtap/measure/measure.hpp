// Every measurement of the engine (include this one header to get them all).
#pragma once

#include "vtap/measure/bulk_density.hpp"
#include "vtap/measure/free_surface.hpp"
#include "vtap/measure/slab_profile.hpp"
#include "vtap/measure/species_profile.hpp"
#include "vtap/measure/sphere_volume.hpp"
