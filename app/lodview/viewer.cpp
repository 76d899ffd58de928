// lodview's window state: the config directory, recent files and the method list.
#include "lodview/viewer.h"

#include "lodlab/io.h"

#include <cstdlib>
#include <fstream>
#include <sys/stat.h>

namespace lodview {

std::string config_file(const char* name) {
    std::string base;
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg)
        base = xdg;
    else if (const char* home = std::getenv("HOME"); home && *home)
        base = std::string(home) + "/.config";
    else
        return "";
    std::string dir = base + "/lodlab";
    ::mkdir(base.c_str(), 0755); // either may exist already
    ::mkdir(dir.c_str(), 0755);
    struct stat st;
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return "";
    return dir + "/" + name;
}

// Recently opened files: one path a line in the config directory beside imgui.ini.
std::string config_file(const char* name);
std::vector<std::string> load_recent() {
    std::vector<std::string> list;
    std::string path = config_file("recent.txt");
    if (path.empty()) return list;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line) && list.size() < 8;)
        if (!line.empty()) list.push_back(line);
    return list;
}
void remember(std::vector<std::string>& recent, const std::string& opened) {
    std::string absolute = opened;
    std::error_code ec;
    auto canonical = std::filesystem::weakly_canonical(opened, ec);
    if (!ec) absolute = canonical.string();
    recent.erase(std::remove(recent.begin(), recent.end(), absolute), recent.end());
    recent.insert(recent.begin(), absolute);
    if (recent.size() > 8) recent.resize(8);
    std::string path = config_file("recent.txt");
    if (path.empty()) return;
    std::string text;
    for (const std::string& r : recent)
        text += r + "\n";
    try {
        lod::write_file_atomic(path, text);
    } catch (const std::exception&) {
        // a read-only config directory: the list lives for this session only
    }
}

std::vector<MethodEntry> base_entries() {
    std::vector<MethodEntry> list;
    for (int m = 0; m < lod::kMeasureCount; ++m) {
        auto d = lod::MethodDescriptor::single(lod::Measure(m));
        list.push_back({d, lod::measure_info(lod::Measure(m)).label, lod::measure_info(lod::Measure(m)).reading});
    }
    list.push_back({lod::MethodDescriptor::fastest_pvlod(), "Fastest", "PVLOD evaluated once (Fig. 17, choice 5)"});
    return list;
}

} // namespace lodview
