#pragma once
/// \file The bonded models' case tables, read as their parameter tables allow (src/io/case_file.cpp): every
/// case kind (plain, genesis, lab, calibration) reads [flat_joint], [parallel_bond] and [linear] here.
#include <string>

#include "contact/bonded_model.hpp"
#include "io/toml_reader.hpp"

namespace crushlab {

/// [flat_joint], every row of its parameter table.
FlatJointParams read_flat_joint_table(TableReader r);
/// Only the run's choices of [flat_joint] (deletion_rule, element_origin), into p.
void read_joint_run_choices(TableReader& r, FlatJointParams& p);
/// [parallel_bond], every row of its parameter table.
ParallelBondSetup read_parallel_bond_table(TableReader r);
/// [linear]: effective_modulus_pa (required), stiffness_ratio (1), friction (0).
void read_linear(TableReader r, LinearParams& p);
/// The bonded material of a specimen to build: [flat_joint], or [parallel_bond] with [linear] (its linear
/// part), one of them; what is missing or doubled is an error naming the table.
BondedMaterial read_bonded_material(TableReader& top, const std::string& path);

/// A material file ([flat_joint], or [parallel_bond] with [linear]; nothing else), checked as a case would
/// check those tables. Throws InputError naming the file, line and key.
BondedMaterial load_material_file(const std::string& path);
/// A genesis or lab case's text with its material tables ([flat_joint], [parallel_bond], [linear]) replaced
/// by those of the material file's text (`crushlab paper --material`, a calibration's base.material). The
/// result is the case re-serialised (its comments are not kept), its first line naming the material file.
std::string case_with_material(const std::string& case_text, const std::string& case_name, const std::string& material_text,
                               const std::string& material_path);

}  // namespace crushlab
