#pragma once
/// \file Lab-test case files: [test] (which test, its speed and stop rule), the specimen as a file or an
/// inline [genesis] + [flat_joint] (or [parallel_bond] + [linear]) block, [simulation] and [output]. Every key is validated before any
/// referenced file is opened; errors name file, line and key (InputError).
#include <optional>
#include <string>

#include "engine/simulation.hpp"
#include "genesis/genesis.hpp"
#include "contact/flat_joint_parameters.hpp"
#include "contact/parallel_bond_parameters.hpp"
#include "lab/lab_procedure.hpp"

namespace crushlab {

/// Material keys a case may give beside test.specimen_file ([flat_joint] or [parallel_bond] with only the
/// parameter table's material rows, and for flat joints the run's choices): the run's material replaces the
/// one stored in the specimen (calibration reuses one packing this way).
struct MaterialOverride {
    std::vector<std::pair<const FlatJointParameter*, double>> values;          ///< [flat_joint]'s rows given, in table order
    std::vector<std::pair<const ParallelBondParameter*, double>> bond_values;  ///< [parallel_bond]'s rows given
    bool any() const { return !values.empty() || !bond_values.empty(); }
    /// base with the given fields replaced.
    FlatJointParams applied_to(FlatJointParams base) const;
    ParallelBondSetup applied_to(ParallelBondSetup base) const;
};

struct LabCase {
    std::string path;                  ///< the case file
    std::string title;
    LabTestSpec test;
    SimulationSettings settings;       ///< damping, time step; the linear model follows the material
    std::string specimen_file;         ///< a .clb to load (resolved against the case's folder), or empty
    std::optional<GenesisSpec> genesis;  ///< else: the specimen is built (once, then cached) from this
    MaterialOverride material;         ///< with specimen_file: replaces the stored material's values
    DeletionRule deletion_rule = DeletionRule::Gap;        ///< [flat_joint] deletion_rule (not stored in specimens)
    ElementOrigin element_origin = ElementOrigin::Global;  ///< [flat_joint] element_origin (idem)
    bool vtk = true;                   ///< ball snapshots at the stages and at the end
    bool plots = true;                 ///< the PNGs of tools/plot_lab.py when the run ends (if matplotlib is there)
    double checkpoint_every_s = 300.0;  ///< wall time between checkpoints [s]; 0: none (but on a signal)
    std::uint64_t checkpoint_every_steps = 0;  ///< also every this many steps; 0: not by steps
    std::uint64_t text_hash = 0;       ///< FNV-1a of the case text (a checkpoint belongs to one case)
};

/// True when the TOML text is a lab-test case (it has a [test] table).
bool is_lab_case_text(const std::string& text);

/// Reads and validates a lab-test case; then reads a genesis import file if the case names one.
LabCase parse_lab_case(const std::string& text, const std::string& path);
LabCase load_lab_case(const std::string& path);

}  // namespace crushlab
