#include "session/run_streams.hpp"

#include "engine/simulation.hpp"

namespace crushlab {

RunStreams::Positions RunStreams::load(BinaryReader& r) {
    Positions p;
    p.history = r.get<StreamPosition>();
    p.cracks = r.get<StreamPosition>();
    return p;
}

RunStreams::RunStreams(const std::filesystem::path& dir, const std::vector<std::string>& columns, bool crack_log,
                       const Positions* resume)
    : history_((dir / "history.csv").string(), columns, resume ? &resume->history : nullptr) {
    if (crack_log) cracks_.emplace((dir / "cracks.csv").string(), resume ? &resume->cracks : nullptr);
}

void RunStreams::save(BinaryWriter& w) {
    w.put(history_.position());
    w.put(cracks_ ? cracks_->position() : StreamPosition{});
}

bool RunStreams::log_cracks(const Simulation& sim, const std::function<CrackLoad()>& load) {
    if (!cracks_ || sim.step_cracks().empty()) return false;
    cracks_->write(sim.step_cracks(), load());
    return true;
}

void RunStreams::flush() {
    history_.flush();
    if (cracks_) cracks_->flush();
}

}  // namespace crushlab
