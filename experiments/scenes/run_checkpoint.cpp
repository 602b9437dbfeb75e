#include "experiments/scenes/run_checkpoint.hpp"

#include "experiments/runtime/interrupt.hpp"

#include "experiments/runtime/run_directory.hpp"

#include <cmath>
#include <stdexcept>

namespace stratadem {

CheckpointClock::CheckpointClock(double every, double every_wall, double progress_now)
    : every_(every), every_wall_(every_wall), next_(every > 0 ? progress_now + every : HUGE_VAL),
      last_(std::chrono::steady_clock::now())
{
}

bool CheckpointClock::due(double progress) const
{
    if (progress >= next_) return true;
    const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - last_;
    return every_wall_ > 0 && wall.count() >= every_wall_;
}

void CheckpointClock::written(double progress)
{
    if (every_ > 0)
        while (next_ <= progress) next_ += every_;
    last_ = std::chrono::steady_clock::now();
}

std::string write_run_checkpoint(const Scene& scene, RunDirectory& dir, const Provenance& prov, Checkpoint& c)
{
    scene.engine->save(c);
    c.put("scene.dt", scene.dt);
    c.f64["scene.critical"] = {scene.critical.dt, scene.critical.k_max, scene.critical.m_min};
    c.i32["scene.critical.coordination"] = {scene.critical.coordination, scene.critical.measured};
    c.put("scene.critical.lambda", scene.critical.lambda);
    c.i64["scene.critical.local"] = {static_cast<std::int64_t>(scene.critical.estimate), scene.critical.id,
                                     scene.critical.partners};
    const std::string file = dir.write_checkpoint(c, prov);
    dir.log("checkpoint " + file + " (step " + std::to_string(scene.engine->step_count()) + ")");
    return file;
}

void stop_interrupted(const Scene& scene, RunDirectory& dir, int signal, const std::string& where,
                      const std::string& file)
{
    const std::string line = "interrupted by " + signal_name(signal) + " at step " +
                             std::to_string(scene.engine->step_count()) + " (" + where + "), checkpoint " + file +
                             "; continue with: stratadem run --resume " + dir.path();
    dir.log(line);
    throw RunInterrupted(signal, line);
}

void restore_run(Scene& scene, RunDirectory& dir, const Checkpoint& c)
{
    scene.engine->restore(c);
    scene.dt = c.real("scene.dt");
    const auto& cr = c.f64s("scene.critical");
    const auto& cz = c.i32s("scene.critical.coordination");
    if (cr.size() != 3 || cz.size() != 2) throw std::runtime_error("checkpoint '" + c.source + "': bad scene.critical");
    CriticalStep& k = scene.critical;
    k = CriticalStep{};
    k.dt = cr[0], k.k_max = cr[1], k.m_min = cr[2], k.coordination = cz[0], k.measured = cz[1];
    if (c.has("scene.critical.local")) {  // written since time.estimate exists
        const auto& l = c.i64s("scene.critical.local");
        if (l.size() != 3 || l[0] < 0 || l[0] > 1)
            throw std::runtime_error("checkpoint '" + c.source + "': bad scene.critical.local");
        k.estimate = static_cast<StepEstimate>(l[0]);
        k.id = l[1];
        k.partners = static_cast<int>(l[2]);
        k.lambda = c.real("scene.critical.lambda");
    }
    dir.restore(c);
}

LoadedCheckpoint load_newest_checkpoint(const std::string& run_dir, const std::string& resolved_config,
                                        std::vector<std::string>& rejected)
{
    const auto files = checkpoint_files(run_dir);
    for (const auto& [index, path] : files) {
        try {
            LoadedCheckpoint l;
            l.data = read_checkpoint(path, &l.prov);
            l.path = path;
            if (l.prov.resolved_config != resolved_config)
                throw std::runtime_error("checkpoint '" + path + "' was written by a run with another configuration");
            return l;
        } catch (const std::exception& e) {
            rejected.push_back(e.what());
        }
    }
    if (files.empty())
        throw std::runtime_error("no checkpoint in '" + run_dir +
                                 "/checkpoints': the run stopped before its first one " +
                                 "(see output.checkpoint_every_* in docs/scenes.md); start it again");
    throw std::runtime_error("no usable checkpoint in '" + run_dir + "/checkpoints' (" + std::to_string(files.size()) +
                             " found, every one damaged)");
}

}  // namespace stratadem
