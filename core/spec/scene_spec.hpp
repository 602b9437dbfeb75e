#pragma once
//! \file scene_spec.hpp  The typed, validated description of a scene (SI units, defaults filled).
//! Produced by read_scene() from a TOML file; consumed by build_scene(). Every field names its unit.
#include "core/spec/lab_spec.hpp"
#include "core/spec/step_estimate.hpp"
#include "core/geometry/vec2.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace stratadem {

//! Which pairs of a material may carry bonds.
enum class BondRule {
    none,         //!< never bonded (repulsion only, plus friction if mu, ks or c0 are set)
    all,          //!< any two touching elements of this material bond
    within_layer  //!< only elements with the same layer id bond (flexural slip)
};

//! The name a scene file uses for a bond rule ("none", "all", "within_layer").
inline const char* bond_rule_name(BondRule r)
{
    return r == BondRule::none ? "none" : (r == BondRule::all ? "all" : "within_layer");
}

//! Where the cohesion C0 of eq. 2 sits (the paper's text allows two readings).
enum class CohesionMode {
    cap,    //!< |Fs| <= C0 + mu*max(Fn,0), spring increments dFs = Ks*vt*dt (SCIENCE.md §2, recommended)
    spring  //!< Fs = Ks*Xs + C0*sign(Xs), capped at mu*max(Fn,0) (eq. 2 as printed)
};

//! One material: micro-parameters of the elements that carry its id.
struct MaterialSpec {
    std::string name;
    double density = 2500.0;  //!< kg/m^3; disc mass = density*pi*r^2 per metre of thickness
    double kn = 2.0e9;        //!< normal spring stiffness, N/m (force on a 1 m thick disc per metre)
    double ks = 0.0;          //!< tangential spring stiffness, N/m
    double mu = 0.0;          //!< inter-particle friction coefficient, dimensionless
    double c0 = 0.0;          //!< cohesion force, N (fault_fold scenes: at paper resolution, scaled with the radii)
    double eps_b = 0.01;      //!< bond breaking strain: breaks at r0 = (1+eps_b)(r_i+r_j), dimensionless
    BondRule bond = BondRule::none;
};

//! Explicit rule for a pair of different materials (default: unbonded, weaker of the two).
struct PairRuleSpec {
    std::string a, b;                                            //!< material names
    double kn = 0.0;      //!< N/m; the reader's default is the smaller kn of the two materials
    double ks = 0.0;      //!< N/m
    double mu = 0.0;      //!< dimensionless
    double c0 = 0.0;      //!< N
    double eps_b = 0.01;  //!< bond breaking strain, dimensionless (as MaterialSpec)
    bool bond = false;                                           //!< whether a-b pairs may bond
    bool within_layer = false;                                   //!< ... only within one layer
};

enum class ParticleSource { pack, hex, file };

//! A dense random polydisperse pack generated in a box (then settled under gravity).
struct PackSpec {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  //!< box corners, m
    double radius_min = 0, radius_max = 0;  //!< m
    int radius_classes = 4;                 //!< number of equally spaced radius sizes; 0 = continuous uniform
    double layer_thickness = 0;             //!< m; layer id = floor((y - y0)/thickness) after settling; 0 = one layer
    std::string material;
};

//! A regular hexagonal block of equal discs (rows along x, touching, at rest length).
struct HexSpec {
    int rows = 0, cols = 0;
    double radius = 0;  //!< m
    Vec2 origin;        //!< centre of the first disc, m
    std::string material;
};

//! Particles read from CSV with header x,y,r[,material][,layer] (m; material by name or index).
struct FileSpec {
    std::string path;      //!< resolved relative to the scene file's folder
    std::string material;  //!< used when the file has no material column
};

struct ParticlesSpec {
    ParticleSource source = ParticleSource::pack;
    PackSpec pack;
    HexSpec hex;
    FileSpec file;
};

//! A rigid body translating at a prescribed velocity; walls and kinematic particles belong to one.
struct BodySpec {
    std::string name;
    Vec2 velocity;  //!< m/s, applied during the run stage only (paused while settling)
};

//! A straight, frictionless, two-sided wall segment (repulsive linear spring).
struct WallSpec {
    std::string name;
    Vec2 from, to;     //!< end points, m
    double kn = 0;     //!< N/m; 0 = the stiffest material kn
    std::string body;  //!< "" = fixed
};

//! Particles whose centres lie in a box become kinematic members of a body.
struct KinematicSpec {
    std::string body;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  //!< selection box, m
};

//! stages.bond_at: bonds form at the start, or after the settling stage (names "start", "after_settle").
enum class BondAt { start = 0, after_settle = 1 };
//! fault_fold.growth (names "none", "weak", "lithified").
enum class Growth { none = 0, weak = 1, lithified = 2 };

struct TimeSpec {
    bool dt_auto = true;
    double dt = 0;             //!< s, used when dt_auto is false; refused above the critical step
    double safety = 0.35;      //!< dt = safety * critical step when auto
    int min_coordination = 6;  //!< coordination assumed at least, for the global critical-step estimate
    StepEstimate estimate = StepEstimate::global;  //!< critical-step estimate (core/spec/step_estimate.hpp)
};

//! The run: optional settling (bodies paused), bond creation, then the loading stage.
struct StagesSpec {
    double settle_time = 0;          //!< s of model time; 0 = no settling stage
    double settle_max_speed = 0;     //!< m/s; settling ends early when every particle is slower; 0 = never early
    BondAt bond_at = BondAt::start;  //!< when bonds form (only for scenes with bonding materials)
    double bond_tolerance = 0;       //!< m; pairs with r - (r_i+r_j) < tolerance bond
    double run_time = 0;             //!< s of model time with the bodies moving
};

struct NeighbourSpec {
    double skin = 0;         //!< m; 0 = 0.2 * smallest radius
    int reorder_every = 10;  //!< reorder particles by cell every this many rebuilds; 0 = never
};

struct GuardSpec {
    double max_speed = 1000.0;  //!< m/s; any faster particle stops the run
    int check_every = 100;      //!< steps between guard checks
    //! Box [x0, x1] x [y0, y1] (m) the free particles must stay in; x1 <= x0 ("none") = no check
    double domain_x0 = 0, domain_y0 = 0, domain_x1 = 0, domain_y1 = 0;
};

struct OutputSpec {
    double snapshot_every = 0;  //!< s of model time between snapshots; 0 = first and last only
    double progress_every = 2;  //!< s of wall time between progress lines; 0 = quiet
    long thermo_every = 1000;   //!< steps between rows of thermo.csv; 0 = no thermo.csv
    //! Restart checkpoints (checkpoints/ckpt_NNNNNN.h5, the last two kept) every this many m of slip
    //! (fault_fold scenes only), s of model time (other scenes only) or s of wall time; 0 = not by that.
    double checkpoint_every_slip = 250;   //!< m of slip
    double checkpoint_every_time = 0;     //!< s of model time
    double checkpoint_every_wall = 1800;  //!< s of wall time
};

//! The paper's experiment (SCIENCE.md §1-3): a layered cover above a rigid basement normal fault.
//! Lengths scale with the resolution: radii, layer thickness, growth interval, bond tolerance and
//! the cohesion force c0 are given at `paper` resolution and multiplied by 1 (paper), 2 (medium) or
//! 4 (coarse), so every layer stays about 3 elements thick.
struct FaultFoldSpec {
    bool enabled = false;  //!< true when the scene has a [fault_fold] table
    Resolution resolution = Resolution::coarse;
    double width = 6250.0;           //!< section width, m
    double height = 2770.0;          //!< cover thickness above the basement, m
    double dip = 70.0;               //!< basement fault dip, degrees
    double tip_x = -1.0;             //!< m from the left wall; < 0 = width / 2
    bool hanging_wall_right = true;  //!< hanging wall to the right of the fault
    double slip = 1500.0;            //!< total slip on the basement fault, m
    double slip_rate = 0.25;         //!< m/s of model time
    double radius_min = 6.25;        //!< m at paper resolution
    double radius_max = 15.625;      //!< m at paper resolution
    int radius_classes = 4;          //!< equally spaced radius sizes
    double layer_thickness = 55.0;   //!< m at paper resolution (about 3 elements)
    std::string cover;               //!< material of the pregrowth cover (required)
    Growth growth = Growth::weak;    //!< growth strata: none, weak (unbonded growth_material), lithified (the cover's)
    std::string growth_material;     //!< material of weak growth strata (required when growth = "weak")
    double growth_interval = 58.5;   //!< m of slip between depositions at paper resolution, scaled with
                                     //!< the radii (55 m / sin 70: one growth layer as thick as a cover layer)
    double sea_level_offset = 0.0;   //!< sea level above the initial top of the cover, m
    double early_late_slip = 475.0;  //!< slip at which the late growth package starts, m
    double bond_tolerance = 0.1;     //!< m at paper resolution: pairs with gap below it bond (keep it
                                     //!< below eps_b (r_i + r_j), or new bonds break at once)
    //! true: a top layer thinner than half a layer (centres within layer_thickness / 2 of its base) joins
    //! the layer below before bonding, so the cover's top is one bonded layer, not a loose veneer
    bool merge_top_sliver = false;
    double grip_eps_b = 0.5;             //!< breaking strain of the cover-basement grip bonds
    double settle_time = 100.0;          //!< s of gravity settling before faulting (upper bound)
    double settle_max_speed = 0.02;      //!< m/s: settling ends once every particle is slower
    double deposit_settle_time = 20.0;   //!< s of settling after each deposition (upper bound)
    double deposit_settle_speed = 0.01;  //!< m/s: ... ends once every particle is slower
    double snapshot_every = 250.0;       //!< m of slip between full snapshots
    double frame_every = 25.0;           //!< m of slip between light frames
    //! Length scale factor of the resolution: 1, 2 or 4 (core/spec/resolution.hpp).
    double scale() const { return length_scale(resolution); }
};

struct SceneSpec {
    std::string source_file;  //!< the TOML file it came from
    std::string name;
    std::uint64_t seed = 1;
    Vec2 gravity{0.0, -9.81};  //!< m/s^2
    double damping = 0.5;      //!< alpha in 1/s: drag force = -alpha * m * v
    CohesionMode cohesion = CohesionMode::cap;
    std::vector<MaterialSpec> materials;
    std::vector<PairRuleSpec> pair_rules;
    ParticlesSpec particles;
    std::vector<BodySpec> bodies;
    std::vector<WallSpec> walls;
    std::vector<KinematicSpec> kinematic;
    TimeSpec time;
    StagesSpec stages;
    NeighbourSpec neighbour;
    GuardSpec guard;
    OutputSpec output;
    FaultFoldSpec fault_fold;
    LabSpec lab;                //!< [lab]: the virtual rock laboratory (stratadem lab ...)
    std::string resolved_toml;  //!< the full configuration with defaults, as TOML text (provenance)
};

}  // namespace stratadem
