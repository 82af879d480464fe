// The layers of src/ import one way (docs/architecture.md, "Layers"): the order is read from that line of
// the docs, the includes from the sources, so the two cannot drift apart.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "support/command.hpp"

namespace {

using crushlab::test::slurp;

namespace fs = std::filesystem;


/// The folders named in order on the docs' "Layers, bottom up:" paragraph.
std::vector<std::string> layer_order(const fs::path& doc) {
    const std::string text = slurp(doc);
    const auto at = text.find("Layers, bottom up:");
    if (at == std::string::npos) return {};
    const std::string para = text.substr(at, text.find("\n\n", at) - at);
    const std::string order = para.substr(0, para.find(". A file"));
    std::vector<std::string> names;  // every `name` in backticks
    for (std::size_t open = order.find('`'); open != std::string::npos; open = order.find('`', open)) {
        const std::size_t close = order.find('`', open + 1);
        if (close == std::string::npos) break;
        names.push_back(order.substr(open + 1, close - open - 1));
        open = close + 1;
    }
    return names;
}

/// Every include of a folder of src that is not its own or one before it, as "file: #include ...", and
/// every folder the order does not name.
std::vector<std::string> upward_includes(const fs::path& src, const std::vector<std::string>& order) {
    std::vector<std::string> found;
    auto rank = [&](const std::string& folder) -> int {
        for (std::size_t k = 0; k < order.size(); ++k)
            if (order[k] == folder) return static_cast<int>(k);
        return -1;
    };
    // The folder of a quoted include ("folder/file.hpp"), or "" for any other line.
    auto included_folder = [](const std::string& line) -> std::string {
        const std::size_t hash = line.find_first_not_of(" \t");
        if (hash == std::string::npos || line.compare(hash, 8, "#include") != 0) return "";
        const std::size_t quote = line.find('"', hash);
        const std::size_t slash = quote == std::string::npos ? quote : line.find('/', quote);
        if (slash == std::string::npos) return "";
        const std::string folder = line.substr(quote + 1, slash - quote - 1);
        return folder.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") == std::string::npos ? folder : "";
    };
    for (const auto& dir : fs::directory_iterator(src)) {
        if (!dir.is_directory()) continue;
        const std::string folder = dir.path().filename().string();
        const int own = rank(folder);
        if (own < 0) {
            found.push_back(folder + "/: a folder the layer order does not name");
            continue;
        }
        for (const auto& file : fs::recursive_directory_iterator(dir.path())) {
            if (!file.is_regular_file()) continue;
            std::istringstream lines(slurp(file.path()));
            std::string line;
            while (std::getline(lines, line)) {
                const std::string to_folder = included_folder(line);
                if (to_folder.empty()) continue;
                const int to = rank(to_folder);
                if (to > own || (to < 0 && fs::is_directory(src / to_folder)))
                    found.push_back(fs::relative(file.path(), src).string() + ": " + line);
            }
        }
    }
    return found;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += "\n  " + x;
    return s;
}

const fs::path kRoot = CRUSHLAB_SOURCE_DIR;

TEST(Layers, SourcesIncludeOnlyDownward) {
    const std::vector<std::string> order = layer_order(kRoot / "docs" / "architecture.md");
    ASSERT_GE(order.size(), 5u) << "docs/architecture.md has no \"Layers, bottom up:\" line";
    EXPECT_EQ(order.front(), "core");
    EXPECT_EQ(order.back(), "python");  // the Python module sits on top, over the command line's library
    ASSERT_GE(order.size(), 2u);
    EXPECT_EQ(order[order.size() - 2], "app");
    const std::vector<std::string> up = upward_includes(kRoot / "src", order);
    EXPECT_TRUE(up.empty()) << "upward includes:" << joined(up);
}

TEST(Layers, APlantedUpwardIncludeIsFound) {
    // A copy of src/ with one upward include planted in core/: the check names that file and line only.
    const fs::path copy = fs::temp_directory_path() / ("crushlab_layers_" + std::to_string(::getpid()));
    fs::remove_all(copy);
    fs::copy(kRoot / "src", copy, fs::copy_options::recursive);
    std::ofstream(copy / "core" / "vec3.hpp", std::ios::app) << "#include \"engine/simulation.hpp\"\n";
    const std::vector<std::string> up = upward_includes(copy, layer_order(kRoot / "docs" / "architecture.md"));
    fs::remove_all(copy);
    ASSERT_EQ(up.size(), 1u) << joined(up);
    EXPECT_EQ(up[0], "core/vec3.hpp: #include \"engine/simulation.hpp\"");
}

}  // namespace
