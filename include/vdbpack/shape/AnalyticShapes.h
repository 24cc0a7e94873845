/// @file shape/AnalyticShapes.h
/// @brief Analytic pellet shapes: sphere, solid cylinder, ring, multi-hole cylinder and
/// lobed extrudates (trilobe, quadrilobe). All dimensions in mm; constructors throw
/// GeometryError with a message naming the bad parameter.
#pragma once

#include <vdbpack/shape/Shape.h>

namespace vdbpack {

/// Sphere of diameter d.
class Sphere final : public Shape {
public:
    /// @param diameter  sphere diameter (mm), > 0
    explicit Sphere(double diameter);
    std::string kind() const override { return "sphere"; }
    std::string describe() const override;
    double volume() const override;
    double surfaceArea() const override;
    double boundingRadius() const override;
    double minWidth() const override { return mD; }
    bool contains(const Vec3d& p) const override;
    void insideRuns(const Vec3d& origin, const Vec3d& dir, double t0, double dt, int n,
                    std::vector<Span>& runs) const override;
    /// Samples the lattice in the world frame: a sphere's voxels do not depend on its
    /// orientation, not even where a sample lies on the surface and rounding in a turned
    /// frame would flip it, so that turning a sphere about its centre is exactly no move.
    std::unique_ptr<LatticeColumns> latticeColumns(const PosedLattice& lattice) const override;
    double diameter() const { return mD; }

private:
    double mD;
};

/// Straight prism along body z, -h/2 <= z <= h/2, whose cross-section is an outer
/// outline minus circular holes parallel to the axis. Base of the cylinder family.
/// A solid cylinder has no holes, a ring one central hole, a multi-hole cylinder n holes
/// of one diameter equally spaced on a pitch circle (the first at +x).
class Cylinder : public Shape {
public:
    struct Hole {
        double x = 0, y = 0;   ///< hole centre in the body frame (mm)
        double diameter = 0;   ///< hole diameter (mm)
    };
    /// @param diameter  outer diameter (mm), > 0
    /// @param height    height along the axis (mm), > 0
    /// @param holes     axial through-holes; each must lie inside the outer circle and
    ///                  they must not touch each other
    Cylinder(double diameter, double height, std::vector<Hole> holes = {});

    std::string kind() const override;
    std::string describe() const override;
    double volume() const override;
    double surfaceArea() const override;
    double boundingRadius() const override;
    Vec3d worldHalfExtents(const Eigen::Matrix3d& worldFromBody) const override;
    double minWidth() const override;
    bool contains(const Vec3d& p) const override;
    void insideRuns(const Vec3d& origin, const Vec3d& dir, double t0, double dt, int n,
                    std::vector<Span>& runs) const override;
    /// @return the solid cylinder of the same diameter and height (pi d^2 h / 4), or
    ///         null for a cylinder without holes
    ShapePtr envelope() const override;

    double diameter() const { return mD; }
    double height() const { return mH; }
    const std::vector<Hole>& holes() const { return mHoles; }

private:
    double mD, mH;
    std::vector<Hole> mHoles;
};

/// Ring (hollow cylinder) with one central hole.
std::shared_ptr<Cylinder> makeRing(double diameter, double height, double holeDiameter);
/// Multi-hole cylinder: @a count holes of @a holeDiameter with centres on a circle of
/// radius @a pitchRadius (mm), equally spaced, the first on the body +x axis.
std::shared_ptr<Cylinder> makeMultiHole(double diameter, double height, int count,
                                        double holeDiameter, double pitchRadius);

/// Lobed extrudate (trilobe n = 3, quadrilobe n = 4) along body z, -L/2 <= z <= L/2.
/// Cross-section: n circles of diameter d_l with centres on a circle of radius
/// r_c (default: neighbouring lobes touch, r_c = d_l / (2 sin(pi / n))), united with the
/// regular polygon through the lobe centres (a filled core, as real extrudates have).
/// The first lobe centre lies on the body +x axis. The figures are exact while no lobe
/// reaches a polygon edge other than its own two: r_c >= d_l / 3 (trilobe),
/// r_c >= d_l / (2 sqrt 2) (quadrilobe); smaller r_c is refused.
class LobedExtrudate final : public Shape {
public:
    /// @param lobes         number of lobes, 3 or 4
    /// @param lobeDiameter  diameter of one lobe (mm), > 0
    /// @param length        extrudate length (mm), > 0
    /// @param centreRadius  radius of the circle through the lobe centres (mm);
    ///                      <= 0 selects touching lobes
    LobedExtrudate(int lobes, double lobeDiameter, double length, double centreRadius = 0);
    std::string kind() const override;
    std::string describe() const override;
    double volume() const override;
    double surfaceArea() const override;
    double boundingRadius() const override;
    Vec3d worldHalfExtents(const Eigen::Matrix3d& worldFromBody) const override;
    double minWidth() const override;
    bool contains(const Vec3d& p) const override;
    void insideRuns(const Vec3d& origin, const Vec3d& dir, double t0, double dt, int n,
                    std::vector<Span>& runs) const override;

    int lobes() const { return mLobes; }
    double lobeDiameter() const { return mDl; }
    double length() const { return mL; }
    /// @return the radius of the circle through the lobe centres in effect (mm)
    double centreRadius() const { return mRc; }

private:
    int mLobes;
    double mDl, mL, mRc;
};

} // namespace vdbpack
