// The parallel bond's parameter table against the documentation's key table (docs/parallel-bond.md §10),
// and the case reader's defaults and range checks against that documentation: the docs give the numbers.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "contact/parallel_bond_parameters.hpp"
#include "core/error.hpp"
#include "io/case_file.hpp"
#include "support/doc_key_table.hpp"

namespace crushlab {
namespace {

using DocRow = test::DocKeyRow;
std::vector<DocRow> doc_rows() { return test::doc_key_rows("parallel-bond.md"); }

TEST(ParallelBondParameters, TheDocsTableIsTheCodes) {
    const std::vector<DocRow> docs = doc_rows();
    const auto table = parallel_bond_parameters();
    ASSERT_EQ(docs.size(), table.size()) << "docs/parallel-bond.md's key table and src/contact/parallel_bond_parameters.cpp differ in length";
    for (std::size_t k = 0; k < docs.size(); ++k) {
        SCOPED_TRACE(docs[k].key);
        EXPECT_EQ(docs[k].key, table[k].key);
        EXPECT_EQ(docs[k].unit, table[k].unit);
        EXPECT_EQ(docs[k].default_text, parameter_default_text(table[k]));
        EXPECT_EQ(docs[k].allowed, parameter_allowed_text(table[k]));
        EXPECT_EQ(docs[k].material, table[k].material);
    }
    // The material rows: the bond's deformability and strength (the linear part's are [linear]'s).
    std::vector<std::string> material;
    for (const auto& q : table)
        if (q.material) material.push_back(q.key);
    EXPECT_EQ(material, (std::vector<std::string>{"bond_effective_modulus_pa", "bond_stiffness_ratio", "bond_tensile_strength_pa",
                                                 "bond_cohesion_pa", "bond_friction_angle_deg"}));
}

/// A plain case of two balls with [linear] and a [parallel_bond] table holding the required keys and `extra`.
std::string case_with(const std::string& extra) {
    return "[simulation]\nsteps = 1\n[linear]\neffective_modulus_pa = 1e9\n[parallel_bond]\n"
           "bond_effective_modulus_pa = 1e9\nbond_stiffness_ratio = 2\nbond_tensile_strength_pa = 1e6\n"
           "bond_cohesion_pa = 1e6\nbond_friction_angle_deg = 30\ninstallation_gap_m = 3e-5\n" + extra +
           "[[balls]]\nid = 1\nposition_m = [0, 0, 0]\nradius_m = 0.001\ndensity_kg_per_m3 = 2650\n"
           "[[balls]]\nid = 2\nposition_m = [0.002, 0, 0]\nradius_m = 0.001\ndensity_kg_per_m3 = 2650\n";
}

TEST(ParallelBondParameters, TheReaderAppliesTheDocumentedDefaults) {
    const CaseConfig c = parse_case(case_with(""), "defaults.toml");
    ASSERT_TRUE(c.parallel_bond);
    for (const DocRow& r : doc_rows()) {
        SCOPED_TRACE(r.key);
        const ParallelBondParameter* q = parallel_bond_parameter(r.key);
        ASSERT_NE(q, nullptr);
        if (r.default_text == "required") continue;
        EXPECT_EQ(q->get(*c.parallel_bond), std::strtod(r.default_text.c_str(), nullptr));
    }
    EXPECT_EQ(c.parallel_bond->installation_gap_m, 3e-5);
    EXPECT_EQ(c.parallel_bond->law.bond_friction_angle_deg, 30.0);
}

TEST(ParallelBondParameters, AValueJustOutsideTheDocumentedRangeIsRefusedNamingTheKey) {
    for (const DocRow& r : doc_rows()) {
        SCOPED_TRACE(r.key);
        std::vector<std::string> bad;  // from the documentation's allowed text
        if (r.allowed.rfind("> ", 0) == 0) bad.push_back(r.allowed.substr(2));
        else if (r.allowed.rfind("≥ ", 0) == 0) bad.push_back("-1e-9");
        else {
            const double lo = std::strtod(r.allowed.c_str() + 1, nullptr);
            const double hi = std::strtod(r.allowed.c_str() + r.allowed.find(", ") + 2, nullptr);
            std::ostringstream a, b;
            a.precision(17), b.precision(17);
            a << (r.allowed[0] == '[' ? lo - 1e-9 : lo);
            b << (r.allowed.back() == ']' ? hi + 1e-9 : hi);
            bad = {a.str(), b.str()};
        }
        for (const std::string& v : bad) {
            std::string text = case_with("");
            const std::string line = r.key + " = ";
            if (const auto at = text.find("\n" + line); at != std::string::npos)
                text.erase(at + 1, text.find('\n', at + 1) - at);  // a required key given once only
            text.insert(text.find("[[balls]]"), line + v + "\n");
            try {
                parse_case(text, "bad.toml");
                ADD_FAILURE() << r.key << " = " << v << " was accepted";
            } catch (const InputError& e) {
                EXPECT_EQ(e.key(), "parallel_bond." + r.key) << e.what();
            }
        }
    }
}

TEST(ParallelBondParameters, ACaseBondsWithOneModelAndNeedsItsLinearPart) {
    std::string both = case_with("");
    both.insert(both.find("[parallel_bond]"), "[flat_joint]\neffective_modulus_pa = 1e9\nstiffness_ratio = 2\nfriction = 0.5\n"
                                              "bond_tensile_strength_pa = 1e6\nbond_cohesion_pa = 1e6\n"
                                              "bond_friction_angle_deg = 30\ninstallation_gap_m = 3e-5\n");
    EXPECT_THROW(parse_case(both, "both.toml"), InputError);
    std::string no_linear = case_with("");
    no_linear.erase(no_linear.find("[linear]"), std::string("[linear]\neffective_modulus_pa = 1e9\n").size());
    try {
        parse_case(no_linear, "no_linear.toml");
        ADD_FAILURE() << "a [parallel_bond] case without [linear] was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("linear part"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace crushlab
