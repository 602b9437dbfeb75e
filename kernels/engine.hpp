#pragma once
//! \file engine.hpp  The stepper: owns the state, neighbour list, bonds, walls and bodies, and
//! advances them with velocity-Verlet. Host code; every per-particle or per-pair loop is a kernel.
#include "core/io/checkpoint_io.hpp"
#include "kernels/bonds.hpp"
#include "kernels/contact_law.hpp"
#include "kernels/guard_domain.hpp"
#include "kernels/neighbour_list.hpp"
#include "kernels/state.hpp"
#include "kernels/time_step.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace stratadem {

//! Raised by the stability guard: the run cannot go on (NaN/Inf, runaway speed).
struct GuardError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct EngineParams {
    double gx = 0.0, gy = -9.81;   //!< gravity, m/s^2
    double damping = 0.0;          //!< alpha, 1/s (drag -alpha m v)
    bool cohesion_in_cap = true;   //!< see CoulombSpring
    double dt = 0.0;               //!< s (set_time_step may change it)
    double skin = 0.0;             //!< m; 0 = 0.2 * smallest radius
    int reorder_every = 10;        //!< reorder by cell every this many rebuilds (0 = never)
    double guard_max_speed = 1e3;  //!< m/s
    int guard_every = 100;         //!< steps
    DomainBox guard_domain;        //!< free particles must stay in it (kernels/guard_domain.hpp); default off
    bool portable_forces = false;  //!< true: the reference force path, never a shortcut: each pair looks its
                                   //!< rule up (no block-shared rule) and the portable per-particle gather
                                   //!< sums (no backend fast path); same bits either way (kernels/forces.hpp)
};

//! A rigid body translating at a prescribed velocity (m/s); walls and kinematic particles follow it.
struct Body {
    double vx = 0, vy = 0;
    double dx = 0, dy = 0;  //!< displacement so far, m
};

class Engine {
public:
    //! rules: nmat x nmat row-major pair-rule table (symmetric).
    Engine(const EngineParams& params, const HostState& particles, const std::vector<PairRule>& rules, int nmat,
           const std::vector<WallSegment>& walls, const std::vector<Body>& bodies);

    //! Bond the pairs that are closer than tolerance (m) and allowed by their rule, skipping pairs
    //! whose ids are both below min_id. Returns how many.
    int create_bonds(double tolerance, std::int64_t min_id = 0);
    //! Critical step estimate for the current configuration (kernels/time_step.hpp): the global
    //! one with Z floored at min_coordination, or the local one (pairs within the skin of touching;
    //! the global one when no free particle has a partner that near).
    CriticalStep critical_step(int min_coordination, StepEstimate estimate = StepEstimate::global) const;
    //! Largest eigenvalue of M^-1 K by power iteration (kernels/time_step.hpp), 1/s^2.
    double stiffness_eigenvalue(int iterations) const;
    //! Re-estimate the critical step at every neighbour-list rebuild (so also after particles are
    //! appended) and bond creation; a step above it throws GuardError. check.on = false: never.
    void check_time_step(const StepCheck& check) { step_check_ = check; }
    const StepCheck& time_step_check() const { return step_check_; }
    void set_time_step(double dt) { params_.dt = dt; }
    //! Bodies move (true) or are paused (false, e.g. while settling).
    void set_bodies_moving(bool moving) { bodies_moving_ = moving; }
    void set_body_velocity(int b, double vx, double vy);

    //! Advance n steps; throws GuardError when the guard trips.
    void run(long nsteps);
    void step();
    //! The guard now (also run every guard_every steps by step()).
    void check_guard() const;

    const State& state() const { return state_; }
    State& state() { return state_; }
    const NeighbourList& neighbours() const { return nl_; }
    const Bonds& bonds() const { return bonds_; }
    const std::vector<Body>& bodies() const { return bodies_; }
    const std::vector<WallSegment>& walls() const { return walls_host_; }
    const View1<WallSegment>& wall_view() const { return walls_; }
    const EngineParams& params() const { return params_; }
    //! The nmat x nmat pair-rule table the engine was built with.
    const std::vector<PairRule>& pair_rules() const { return rules_host_; }
    int material_count() const { return nmat_; }
    bool frictional() const { return friction_; }
    bool bonded() const { return bonds_.count > 0; }
    long step_count() const { return steps_; }
    double time() const { return time_; }
    int rebuild_count() const { return rebuilds_; }
    //! Tangential history per listed pair (empty when no rule has friction).
    const View1<double>& tangential_history() const { return history_; }
    //! Force on pair_i of each listed pair from the last evaluation, N.
    const VecView& pair_forces() const { return fpair_; }
    //! Index of each listed pair's intact bond, or -1 (a bond that breaks is dropped at once).
    const View1<int>& pair_bond() const { return pair_bond_; }
    //! Per block of pair_block listed pairs: the rule table entry all its pairs share, or -1.
    const View1<int>& block_rule() const { return block_rule_; }

    //! Replace all particles and rebuild everything that depends on them (history is reset).
    void set_particles(const HostState& particles);
    //! Add particles (growth strata) after the existing ones; contact history and bonds are kept.
    void append_particles(const HostState& extra);
    //! One more than the largest particle id.
    std::int64_t id_limit() const;
    //! Recompute forces from the current positions (after an external change). Idempotent: the
    //! tangential springs are not advanced (their increment belongs to a time step).
    void refresh_forces();

    //! Adds the complete engine state to c (entries "engine.*"; kernels/engine_checkpoint.cpp): an
    //! engine restored from it continues bit-identically.
    void save(Checkpoint& c) const;
    //! Replaces the whole state by one from save(). The engine must have been built from the same
    //! scene (pair rules, walls, bodies); a mismatch throws std::runtime_error naming it.
    void restore(const Checkpoint& c);

private:
    //! Forces at the current positions; tangential springs advance by ks vt dt_increment.
    template <bool Bonded, bool Friction> void compute_forces(double dt_increment);
    void dispatch_forces(double dt_increment);
    void rebuild();
    //! block_rule_ for the current list (derived: recomputed at each rebuild and restore, never saved).
    void refresh_block_rules();
    //! The re-estimate of step_check_ (a GuardError naming `when` if dt is above it).
    void verify_time_step(const char* when);
    StiffnessInput stiffness_input() const;
    void move_bodies();
    //! walls_host_ -> walls_ (through walls_mirror_).
    void copy_walls_to_device();
    //! Largest squared displacement of a wall since the last rebuild, m^2.
    double wall_moved2() const;

    EngineParams params_;
    State state_;
    NeighbourList nl_;
    Bonds bonds_;
    std::vector<PairRule> rules_host_;
    View1<PairRule> rules_;
    int nmat_ = 1;
    bool friction_ = false;
    double cutoff_scale_ = 1.0;
    std::vector<WallSegment> walls_host_;
    View1<WallSegment> walls_;
    View1<WallSegment>::host_mirror_type walls_mirror_;
    std::vector<Body> bodies_;
    VecView body_velocity_;
    VecView::host_mirror_type body_velocity_host_;  //!< staging for move_bodies
    bool bodies_moving_ = true;
    View1<double> history_;
    View1<int> pair_bond_;
    View1<int> near_wall_;                     //!< per slot: within r + skin of a wall at the last rebuild
    std::vector<WallSegment> walls_at_build_;  //!< wall positions at the last rebuild
    VecView fpair_;
    View1<int> block_rule_;  //!< per block of pairs: their shared rule or -1 (kernels/forces.hpp, block_rules)
    // persistent buffers behind history_, fpair_, near_wall_ and block_rule_ (rebuild takes their leading part;
    // history is remapped from one buffer into the other), and the neighbour list's work arrays
    View1<double> history_store_, history_spare_;
    VecView fpair_store_;
    View1<int> near_wall_store_;
    View1<int> block_rule_store_;
    NeighbourWorkspace nl_work_;
    long steps_ = 0;
    double time_ = 0;
    int rebuilds_ = 0;
    StepCheck step_check_;
};

}  // namespace stratadem
