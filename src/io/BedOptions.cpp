/// @file io/BedOptions.cpp
/// @brief The bed-file options registry: the one place that names every key, its unit,
/// default, valid range and meaning.
#include "io/BedOptions.h"

#include <vdbpack/Error.h>
#include <vdbpack/container/Container.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/packing/MotionModel.h>
#include <vdbpack/shape/AnalyticShapes.h>
#include <vdbpack/shape/MeshShape.h>

#include <algorithm>
#include <cmath>

namespace vdbpack::detail {

namespace {

constexpr double INT_MAX_D = 2147483647.0;
constexpr double INT64_MAX_D = 9223372036854775807.0;

// Accessor helpers: an option bound to a double, int or int64 member of Bed (or of the
// PackInput it is).
Option numberOption(const char* section, const char* key, const char* unit, Range range,
                    const char* help, double Bed::*outer, bool required = false)
{
    return {section, key, ValueType::Number, unit, range, {}, required, help,
            [outer](const Bed& b) { Value v; v.number = b.*outer; return v; },
            [outer](Bed& b, const Value& v) { b.*outer = v.number; }};
}

template <class Owner, class Params, class Field>
Option numberField(const char* section, const char* key, const char* unit, Range range,
                   const char* help, Params Owner::*params, Field Params::*field)
{
    return {section, key, ValueType::Number, unit, range, {}, false, help,
            [=](const Bed& b) { Value v; v.number = double((b.*params).*field); return v; },
            [=](Bed& b, const Value& v) { (b.*params).*field = Field(v.number); }};
}

template <class Owner, class Params, class Field>
Option integerField(const char* section, const char* key, const char* unit, Range range,
                    const char* help, Params Owner::*params, Field Params::*field)
{
    return {section, key, ValueType::Integer, unit, range, {}, false, help,
            [=](const Bed& b) { Value v; v.integer = int64_t((b.*params).*field); return v; },
            [=](Bed& b, const Value& v) { (b.*params).*field = Field(v.integer); }};
}

/// An option bound to a number field of a motion model's own parameters (PackParams::walk,
/// PackParams::cgp).
template <class Model, class Field>
Option modelField(const char* section, const char* key, const char* unit, Range range, const char* help,
                  Model PackParams::*model, Field Model::*field)
{
    return {section, key, ValueType::Number, unit, range, {}, false, help,
            [=](const Bed& b) { Value v; v.number = double((b.packing.*model).*field); return v; },
            [=](Bed& b, const Value& v) { (b.packing.*model).*field = Field(v.number); }};
}

std::vector<Option> makeOptions()
{
    std::vector<Option> o;
    // [grid]
    o.push_back(numberOption("grid", "voxel_size", "mm", Range::positive(),
        "edge length h of one cubic lattice voxel; every pellet must be at least 8 voxels "
        "across and the grid must fit in memory", &Bed::voxelSize, true));

    // [feed]
    o.push_back({"feed", "count", ValueType::Integer, "pellets", Range::closed(0, INT64_MAX_D), {},
        false, "number of pellets to feed in all; 0 = no count limit (feed until fill_height); "
        "when every kind gives a count it must equal their sum",
        [](const Bed& b) { Value v; v.integer = b.population.totalCount; return v; },
        [](Bed& b, const Value& v) { b.population.totalCount = long(v.integer); }});
    o.push_back({"feed", "fill_height", ValueType::Number, "mm", Range::atLeast(0), {}, false,
        "stop feeding when the bed surface (the median top of the landed pellets over the "
        "cross-section) reaches this height above the base; 0 = off; at most the container height",
        [](const Bed& b) { Value v; v.number = b.population.fillHeight; return v; },
        [](Bed& b, const Value& v) { b.population.fillHeight = v.number; }});
    o.push_back({"feed", "fill_tolerance", ValueType::Number, "pellet diameters", Range::atLeast(0), {}, false,
        "with fill_height: when every pellet is at rest and the surface has settled more than "
        "this many pellet diameters (the largest d_pv) below fill_height, feeding resumes at "
        "feed_rate until the surface reaches fill_height again (a top-up, as when pouring more); "
        "a loose bed that settles far below the height it was poured to is topped up",
        [](const Bed& b) { Value v; v.number = b.population.fillTolerance; return v; },
        [](Bed& b, const Value& v) { b.population.fillTolerance = v.number; }});

    // [packing]
    using P = PackParams;
    const auto pk = &Bed::packing;
    std::vector<std::string> modes;
    for (const MotionModelInfo& m : motionModels()) modes.push_back(m.name);
    o.push_back({"packing", "mode", ValueType::Choice, "", Range::any(), modes, false,
        "motion model: \"walk\" (random walk, DigiPac) or \"cgp\" (collision-guided packing, "
        "DigiCGP)",
        [](const Bed& b) { Value v; v.text = toString(b.packing.mode); return v; },
        [](Bed& b, const Value& v) { b.packing.mode = findMotionModel(v.text)->mode; }});
    o.push_back(numberField("packing", "rebound_probability", "", Range::closed(0, 1),
        "rebounding probability p_r: the chance that an upward (+z) unit move is carried out "
        "(0 = never up; in cgp it also sets how high a tap lifts a pellet)",
        pk, &P::reboundProbability));
    o.push_back(numberField("packing", "feed_rate", "pellets per 100 steps", Range::positive(),
        "pellets fed per 100 steps of feed_rate_voxel mm of fall (the paper's 3 per 100 steps of "
        "one 0.2 mm voxel); scaled to the step's fall",
        pk, &P::feedRate));
    o.push_back(numberField("packing", "feed_rate_voxel", "mm", Range::atLeast(0),
        "the fall per step at which feed_rate holds (the paper's steps are one 0.2 mm voxel); "
        "the engine feeds feed_rate x (fall of one step) / feed_rate_voxel pellets per 100 steps, "
        "so that pellets fall as far between two entries at any voxel size and step length; "
        "0 = feed_rate per 100 steps as they are", pk, &P::feedRateVoxel));
    o.push_back(numberField("packing", "orifice_ratio", "", Range{0, 1, true, false},
        "fraction of the container diameter over which pellets enter (1 = the whole "
        "cross-section)", pk, &P::orificeRatio));
    o.push_back(numberField("packing", "drop_height", "d_pv", Range::atLeast(0),
        "gap between a new pellet and the bed top at release, in pellet diameters (the "
        "largest d_pv of the kinds)", pk, &P::dropHeight));
    o.push_back(integerField("packing", "seed", "", Range::closed(0, INT64_MAX_D),
        "random seed; the same bed file and seed give the same bed", pk, &P::seed));
    o.push_back(numberField("packing", "step_length", "mm", Range::atLeast(0),
        "how far a free-falling pellet falls in one step: the unit of time (a pellet's moves in "
        "one step add up to this, whatever the voxel size); at least one voxel; 0 = one voxel "
        "per step, the paper's clock", pk, &P::stepLength));
    o.push_back(integerField("packing", "settle_steps", "steps", Range::closed(1, INT_MAX_D),
        "a pellet is at rest after this many steps without sinking", pk, &P::settleSteps));
    o.push_back(numberField("packing", "settle_distance", "mm", Range::atLeast(0),
        "a pellet whose centre of mass sinks more than this below its settling reference starts "
        "its settling window again (hops, rocking and sideways shuffles do not)", pk,
        &P::settleDistance));
    o.push_back(numberField("packing", "lock_depth", "d_pv", Range::positive(),
        "depth below the bed top at which resting pellets lock (become static obstacles), "
        "in pellet diameters (the largest d_pv)", pk, &P::lockDepth));
    o.push_back({"packing", "sleep", ValueType::Choice, "", Range::any(), {"off", "on"}, false,
        "\"on\": a pellet at rest takes no turns while no pellet that is not at rest comes "
        "within reach of it (as rigid-body solvers let resting bodies sleep); the taps of the "
        "resting pellets are part of the compaction, so a bed packs in about half the time but "
        "about 0.01 looser than with \"off\", the calibrated default (docs/engine.md)",
        [](const Bed& b) { Value v; v.text = b.packing.sleep ? "on" : "off"; return v; },
        [](Bed& b, const Value& v) { b.packing.sleep = v.text == "on"; }});
    o.push_back(integerField("packing", "max_steps", "steps", Range::closed(1, INT64_MAX_D),
        "the run stops after this many steps", pk, &P::maxSteps));
    o.push_back(numberField("packing", "rotation_cap", "mm", Range::positive(),
        "largest distance any point of a pellet sweeps in one rotation trial", pk, &P::rotationCap));
    o.push_back(integerField("packing", "rotation_retries", "", Range::closed(0, INT_MAX_D),
        "how often a blocked rotation is retried at half the angle before it is given up", pk,
        &P::rotationRetries));
    o.push_back(integerField("packing", "feed_block_limit", "steps", Range::closed(1, INT64_MAX_D),
        "steps a new pellet may wait for a free entry position before the run stops", pk,
        &P::feedBlockLimit));

    // [packing], the walk's own
    using W = WalkParams;
    o.push_back(modelField("packing", "walk_rotation_probability", "", Range::closed(0, 1),
        "walk: the chance per turn of a random rotation trial", &P::walk, &W::rotationProbability));

    // [packing], cgp's own
    using C = CgpParams;
    o.push_back(modelField("packing", "tap_probability", "", Range::closed(0, 1),
        "cgp: the chance per turn, when the gravity trial is blocked, of a tap (a vibration: "
        "lift, shift, turn, fall); 0 = without taps", &P::cgp, &C::tapProbability));
    o.push_back(modelField("packing", "tap_amplitude", "mm", Range::positive(),
        "cgp: the most a tap lifts a pellet (each upward voxel with rebound_probability) and "
        "shifts it sideways (in a random direction); the model's compaction knob, calibrated on "
        "bed HC1 (docs/calibration.md)", &P::cgp, &C::tapAmplitude));
    o.push_back(modelField("packing", "tap_rotation_probability", "", Range::closed(0, 1),
        "cgp: the chance that a tap also turns the pellet in the air (a random rotation up to "
        "rotation_cap)", &P::cgp, &C::tapRotationProbability));
    o.push_back({"packing", "tipping", ValueType::Choice, "", Range::any(), {"support", "torque"}, false,
        "cgp: how a pellet turns on its contacts below: \"support\" (it tips over about the edge "
        "of its support when its centre of mass lies outside it, or within tip_margin of its "
        "edge) or \"torque\" (the paper read literally: along the torque of every contact below, "
        "about the centre of mass)",
        [](const Bed& b) { Value v; v.text = toString(b.packing.cgp.tipping); return v; },
        [](Bed& b, const Value& v) { b.packing.cgp.tipping = v.text == "torque" ? CgpTipping::Torque : CgpTipping::Support; }});
    o.push_back(modelField("packing", "tip_margin", "mm", Range::atLeast(0),
        "cgp: a pellet whose centre of mass lies inside its support but within this of the "
        "support's edge tips over (the edge rounding of a real pellet)", &P::cgp, &C::tipMargin));
    o.push_back({"packing", "pivots", ValueType::Choice, "", Range::any(), {"on", "off"}, false,
        "cgp: \"on\": a blocked rotation is retried about the voxel that blocked it, kept when "
        "the centre of mass does not rise (a rise only with rebound_probability); \"off\": "
        "rotations about the centre of mass only",
        [](const Bed& b) { Value v; v.text = b.packing.cgp.pivots ? "on" : "off"; return v; },
        [](Bed& b, const Value& v) { b.packing.cgp.pivots = v.text == "on"; }});
    o.push_back({"packing", "translation", ValueType::Choice, "", Range::any(), {"descent", "guided"}, false,
        "cgp: where the contacts move a pellet that cannot fall straight down: \"descent\" (along "
        "gravity projected onto the motions its contacts, below and to the sides, allow: down a "
        "slope, along a groove or a wall, not at all when they cradle it) or \"guided\" (the paper "
        "read literally: along the net push of its contacts below, each axis with the chance of its "
        "share, the vertical first, an upward move with rebound_probability)",
        [](const Bed& b) { Value v; v.text = toString(b.packing.cgp.translation); return v; },
        [](Bed& b, const Value& v) { b.packing.cgp.translation = v.text == "guided" ? CgpTranslation::Guided : CgpTranslation::Descent; }});
    o.push_back(modelField("packing", "slide_probability", "", Range::closed(0, 1),
        "cgp: the chance per turn without a tap or a tip, when the gravity trial is blocked, "
        "of a slide trial: sideways unit steps in one random direction (of 8), each followed by "
        "a gravity trial, kept when one succeeds (the pellet went down), else undone; 0 = "
        "without it", &P::cgp, &C::slideProbability));
    o.push_back(modelField("packing", "slide_reach", "mm", Range::positive(),
        "cgp: the longest sideways path of a slide trial", &P::cgp, &C::slideReach));

    // [analysis]
    using A = AnalysisParams;
    const auto an = &Bed::analysis;
    o.push_back(integerField("analysis", "rings", "", Range::closed(1, INT_MAX_D),
        "number of equal-width radial rings from the outer wall to the axis (a ring must be "
        "at least one voxel wide)", an, &A::rings));
    o.push_back(integerField("analysis", "slice", "voxels", Range::closed(1, INT_MAX_D),
        "thickness of one axial slice", an, &A::sliceVoxels));
    o.push_back({"analysis", "height", ValueType::NumberOrAuto, "mm", Range::positive(), {}, false,
        "packing height H up to which the bed is measured, or \"auto\" to find the top of "
        "the dense packing; at most the container height",
        [](const Bed& b) { Value v; v.number = std::max(b.analysis.height, 0.0); return v; },
        [](Bed& b, const Value& v) { b.analysis.height = v.number; }});
    o.push_back(numberField("analysis", "end_exclusion", "d_pv", Range::atLeast(0),
        "length cut off at the base and below H before the bulk voidage is averaged, in "
        "pellet diameters (the largest d_pv)", an, &A::endExclusion));
    return o;
}

constexpr double DEFAULT_WALL = 0.6; // mm: the paper's HC4 wall (3 voxels of 0.2 mm)

GeometryKey numberKey(const char* key, const char* unit, Range range, const char* help)
{
    return {key, ValueType::Number, unit, range, true, 0, help};
}

GeometryKey optionalKey(const char* key, const char* unit, Range range, double def, const char* help)
{
    return {key, ValueType::Number, unit, range, false, def, help};
}

/// The length unit of a mesh file: sets unit_scale.
GeometryKey unitKey()
{
    GeometryKey k = {"unit", ValueType::Choice, "", Range::any(), false, 0,
                     "length unit of the file's coordinates: \"mm\", \"cm\", \"m\", \"in\" or \"um\" (sets "
                     "unit_scale to 1, 10, 1000, 25.4 or 0.001; give one of the two)"};
    k.choices = {"mm", "cm", "m", "in", "um"};
    k.defaultChoice = "mm";
    k.setsKey = "unit_scale";
    k.choiceNumbers = {1.0, 10.0, 1000.0, 25.4, 0.001};
    return k;
}

const char* UNIT_SCALE_HELP = "factor that turns the file's coordinates into mm (1000 for metres); or give unit";

const char* WALL_HELP = "thickness of the side wall (at least one voxel)";
const char* BASE_HELP = "thickness of the base below z = 0 (at least one voxel)";

std::vector<GeometryType> makeContainerTypes()
{
    return {
        {"column", "Cylindrical column, axis x = y = 0, inside of the base at z = 0, optionally with internal tubes",
         {numberKey("inner_diameter", "mm", Range::positive(), "inner diameter D of the column"),
          numberKey("height", "mm", Range::positive(), "interior height from the inside of the base to the top"),
          optionalKey("wall_thickness", "mm", Range::positive(), DEFAULT_WALL, WALL_HELP),
          optionalKey("base_thickness", "mm", Range::positive(), DEFAULT_WALL, BASE_HELP),
          {"tubes", ValueType::Tubes, "mm", Range::any(), false, 0,
           "internal tubes running the full height, an array of inline tables "
           "{ x = , y = , diameter = }; each inside the column, none overlapping"}},
         [](const GeometrySpec& s, double) -> ContainerPtr {
             return std::make_shared<Column>(s.number("inner_diameter"), s.number("height"), s.number("wall_thickness"),
                                             s.number("base_thickness"), s.tubes);
         },
         {}},
        {"box", "Rectangular box, interior [-size_x/2, size_x/2] x [-size_y/2, size_y/2] x [0, height]",
         {numberKey("size_x", "mm", Range::positive(), "interior length along x"),
          numberKey("size_y", "mm", Range::positive(), "interior length along y"),
          numberKey("height", "mm", Range::positive(), "interior height from the inside of the base to the top"),
          optionalKey("wall_thickness", "mm", Range::positive(), DEFAULT_WALL, WALL_HELP),
          optionalKey("base_thickness", "mm", Range::positive(), DEFAULT_WALL, BASE_HELP)},
         [](const GeometrySpec& s, double) -> ContainerPtr {
             return std::make_shared<BoxContainer>(s.number("size_x"), s.number("size_y"), s.number("height"),
                                                   s.number("wall_thickness"), s.number("base_thickness"));
         },
         {}},
        {"mesh", "Vessel whose inner surface is a closed triangle mesh, lowest point at z = 0, bounding-box centre on the axis",
         {{"file", ValueType::Path, "", Range::any(), true, 0,
           "closed triangle mesh of the vessel's inner surface (STL, OBJ, PLY, ...), relative to the bed file's folder"},
          unitKey(),
          optionalKey("unit_scale", "", Range::positive(), 1.0, UNIT_SCALE_HELP),
          optionalKey("wall_thickness", "mm", Range::positive(), DEFAULT_WALL,
                      "thickness of the obstacle shell outside the mesh surface (at least one voxel)")},
         [](const GeometrySpec& s, double sample) -> ContainerPtr {
             return std::make_shared<MeshVessel>(s.file, s.number("unit_scale", 1), s.number("wall_thickness"), sample);
         },
         {}},
    };
}

/// The axes of a mesh pellet's body frame.
GeometryKey axesKey()
{
    GeometryKey k = {"axes", ValueType::Choice, "", Range::any(), false, 0,
                     "body frame of the pellet, origin at its centre of mass: \"principal\" = its principal axes "
                     "of inertia, body z along the one whose moment differs most from the other two (a cylinder's "
                     "or a ring's axis: the tilt figures use it); \"file\" = the file's own axes"};
    k.choices = {"principal", "file"};
    k.defaultChoice = "principal";
    return k;
}

/// The constructor of a lobed extrudate with @a lobes lobes.
std::function<ShapePtr(const GeometrySpec&, double)> lobed(int lobes)
{
    return [lobes](const GeometrySpec& s, double) -> ShapePtr {
        return std::make_shared<LobedExtrudate>(lobes, s.number("lobe_diameter"), s.number("length"),
                                                s.number("centre_radius"));
    };
}

std::vector<GeometryType> makeShapeTypes()
{
    const GeometryKey diameter = numberKey("diameter", "mm", Range::positive(), "outer diameter d");
    const GeometryKey height = numberKey("height", "mm", Range::positive(), "height h along the pellet axis");
    const GeometryKey lobeDiameter = numberKey("lobe_diameter", "mm", Range::positive(), "diameter d_l of one lobe");
    const GeometryKey length = numberKey("length", "mm", Range::positive(), "length L of the extrudate along its axis");
    const GeometryKey centreRadius = optionalKey("centre_radius", "mm", Range::atLeast(0), 0,
        "radius of the circle through the lobe centres; 0 = neighbouring lobes touch (r_c = d_l / (2 sin(pi/n)))");
    return {
        {"sphere", "Sphere", {numberKey("diameter", "mm", Range::positive(), "sphere diameter")}, {},
         [](const GeometrySpec& s, double) -> ShapePtr { return std::make_shared<Sphere>(s.number("diameter")); }},
        {"cylinder", "Solid cylinder, axis along body z", {diameter, height}, {},
         [](const GeometrySpec& s, double) -> ShapePtr {
             return std::make_shared<Cylinder>(s.number("diameter"), s.number("height"));
         }},
        {"ring", "Hollow cylinder with one central axial hole", {diameter, height,
          numberKey("hole_diameter", "mm", Range::positive(), "diameter of the central hole (smaller than diameter)")}, {},
         [](const GeometrySpec& s, double) {
             return makeRing(s.number("diameter"), s.number("height"), s.number("hole_diameter"));
         }},
        {"multihole", "Cylinder with hole_count equal axial holes on a pitch circle, the first on body +x",
         {diameter, height,
          {"hole_count", ValueType::Integer, "", Range::closed(1, 1000), true, 0, "number of axial holes"},
          numberKey("hole_diameter", "mm", Range::positive(), "diameter of each hole"),
          numberKey("pitch_radius", "mm", Range::atLeast(0),
                    "distance of the hole centres from the axis; the holes must lie inside the pellet and not touch")}, {},
         [](const GeometrySpec& s, double) {
             return makeMultiHole(s.number("diameter"), s.number("height"), int(s.number("hole_count")),
                                  s.number("hole_diameter"), s.number("pitch_radius"));
         }},
        {"trilobe", "Three-lobed extrudate, axis along body z", {lobeDiameter, length, centreRadius}, {}, lobed(3)},
        {"quadrilobe", "Four-lobed extrudate, axis along body z", {lobeDiameter, length, centreRadius}, {}, lobed(4)},
        {"mesh", "Closed triangle mesh of one body; body frame at the centre of mass, along the principal axes of inertia (axes)",
         {{"file", ValueType::Path, "", Range::any(), true, 0,
           "closed triangle mesh of the pellet (STL, OBJ, PLY, ...), relative to the bed file's folder"},
          unitKey(),
          optionalKey("unit_scale", "", Range::positive(), 1.0, UNIT_SCALE_HELP),
          optionalKey("close_holes", "mm", Range::atLeast(0), 0.0,
                      "holes of the surface up to this size across are closed with a patch (a triangle, or a fan "
                      "about the hole's centre), said in run.json; a larger hole is refused with its size and place; "
                      "0 = an open surface is refused"),
          axesKey()},
         {},
         [](const GeometrySpec& s, double sample) -> ShapePtr {
             const MeshAxes axes = s.text("axes", "principal") == "file" ? MeshAxes::File : MeshAxes::Principal;
             return std::make_shared<MeshShape>(s.file, s.number("unit_scale", 1), sample, s.number("close_holes", 0),
                                                axes);
         }},
    };
}

} // namespace

bool Range::contains(double v) const
{
    if (std::isnan(v)) return false;
    if (loOpen ? !(v > lo) : !(v >= lo)) return false;
    if (hiOpen ? !(v < hi) : !(v <= hi)) return false;
    return true;
}

std::string Range::text() const
{
    const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
    if (hasLo && hasHi && hi < 1e9) {
        return std::string("in ") + (loOpen ? "(" : "[") + shortNumber(lo) + ", " +
               shortNumber(hi) + (hiOpen ? ")" : "]");
    }
    if (hasLo) return std::string(loOpen ? "> " : ">= ") + shortNumber(lo);
    if (hasHi) return std::string(hiOpen ? "< " : "<= ") + shortNumber(hi);
    return "any";
}

const std::vector<Option>& options()
{
    static const std::vector<Option> table = makeOptions();
    return table;
}

const Option* findOption(const std::string& section, const std::string& key)
{
    for (const Option& o : options()) {
        if (section == o.section && key == o.key) return &o;
    }
    return nullptr;
}

const std::vector<GeometryType>& containerTypes()
{
    static const std::vector<GeometryType> table = makeContainerTypes();
    return table;
}

const std::vector<GeometryType>& shapeTypes()
{
    static const std::vector<GeometryType> table = makeShapeTypes();
    return table;
}

const std::vector<GeometryKey>& pelletCommonKeys()
{
    static const std::vector<GeometryKey> keys = {
        {"name", ValueType::Text, "", Range::any(), false, 0,
         "name of the pellet kind in outputs (default: the shape); names must differ"},
        {"shape", ValueType::Choice, "", Range::any(), true, 0,
         "pellet shape: \"sphere\", \"cylinder\", \"ring\", \"multihole\", \"trilobe\", \"quadrilobe\" or \"mesh\""},
        {"count", ValueType::Integer, "pellets", Range::closed(1, INT64_MAX_D), false, 0,
         "number of pellets of this kind to feed (give every kind a count, or every kind a fraction)"},
        {"fraction", ValueType::Number, "", Range{0, 1, true, false}, false, 0,
         "number fraction of the feed of this kind; the fractions sum to 1 (a single kind "
         "without count or fraction is the whole feed)"},
    };
    return keys;
}

const GeometryKey& containerTypeKey()
{
    static const GeometryKey key = {"type", ValueType::Choice, "", Range::any(), true, 0,
                                    "container type: \"column\", \"box\" or \"mesh\""};
    return key;
}

const std::vector<GeometryKey>& tubeKeys()
{
    static const std::vector<GeometryKey> keys = {
        optionalKey("x", "mm", Range::any(), 0, "x of the tube centre"),
        optionalKey("y", "mm", Range::any(), 0, "y of the tube centre"),
        numberKey("diameter", "mm", Range::positive(), "outer diameter of the tube"),
    };
    return keys;
}

const GeometryType* findType(const std::vector<GeometryType>& types, const std::string& name)
{
    for (const GeometryType& t : types) {
        if (name == t.name) return &t;
    }
    return nullptr;
}

const GeometryKey* findKey(const std::vector<GeometryKey>& keys, const std::string& key)
{
    for (const GeometryKey& k : keys) {
        if (key == k.key) return &k;
    }
    return nullptr;
}

std::string typeNames(const std::vector<GeometryType>& types, bool quoted)
{
    std::string s;
    for (size_t i = 0; i < types.size(); ++i) {
        if (i) s += i + 1 == types.size() ? " or " : ", ";
        s += quoted ? quoteString(types[i].name) : std::string(types[i].name);
    }
    return s;
}

} // namespace vdbpack::detail

namespace vdbpack {

double meshUnitScale(const std::string& unit)
{
    const detail::GeometryKey key = detail::unitKey();
    for (size_t i = 0; i < key.choices.size(); ++i)
        if (key.choices[i] == unit) return key.choiceNumbers[i];
    std::string names;
    for (size_t i = 0; i < key.choices.size(); ++i) names += (i ? ", " : "") + detail::quoteString(key.choices[i]);
    throw Error("unknown length unit " + detail::quoteString(unit) + ": expected one of " + names);
}

} // namespace vdbpack
