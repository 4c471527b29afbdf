// Walls of the rigid container, described in the container frame (the world adds ContainerTrajectory's offset and
// velocity). Each wall type is a separate class behind this small interface; the world only calls find_contacts.
// Walls are infinitely thin and, except PlaneWall, two-sided: the normal always points from the wall towards the
// sphere centre, so a grain on either side is pushed away from the wall (a grain spilled over a rim is not sucked in).
#pragma once

#include "vtap/vec3.hpp"

namespace vtap {

struct WallContact {
    int feature;      // which part of the wall (each wall type documents its feature ids); also keys the history
    Vec3 normal;      // unit, from the wall towards the sphere centre
    double overlap_m; // > 0
    Vec3 point_m;     // nearest point of the feature to the centre (container frame)
};

class Wall {
public:
    virtual ~Wall() = default;
    // Number of distinct features (feature ids are 0 .. num_features()-1).
    virtual int num_features() const = 0;
    // Contacts of a sphere (centre in the container frame) with this wall; writes at most max_out and returns how
    // many were written. A sphere touches each feature at most once; max_contacts_per_sphere() bounds the count.
    virtual int find_contacts(const Vec3& centre_m, double radius_m, WallContact* out, int max_out) const = 0;
    // Upper bound of find_contacts' result (size the out buffer with it).
    virtual int max_contacts_per_sphere() const { return num_features(); }

    int material = 0;  // index into the world's wall materials
};

}  // namespace vtap
