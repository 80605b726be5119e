#include "tribomc/ensemble/scene_source.hpp"

#include <filesystem>

#include "tribomc/io/h5.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"

namespace tribomc::ensemble {

namespace {

// The scene attribute of a result file (or of the .tmp a killed creation left), and its event cap.
std::string stored_scene(const std::string& file, const std::string& shown, std::int64_t& events_cap) {
    try {
        io::Handle f = io::open_file(file, false);
        if (!io::has_attr(f, "scene"))
            throw ConfigError("SCENE", shown, "a scene file (TOML) or a result file of tribomc run",
                              "an HDF5 file without a scene attribute");
        if (io::exists(f, "events")) {
            io::Handle g = io::open_group(f, "events");
            if (io::has_attr(g, "cap")) events_cap = io::read_attr_int(g, "cap");
        }
        return io::read_attr_string(f, "scene");
    } catch (const io::H5Error& e) {
        throw ConfigError("SCENE", shown, "a scene file (TOML) or a readable result file of tribomc run",
                          std::string("cannot be read: ") + e.what());
    }
}

}  // namespace

SceneSource scene_source(const RunOptions& o) {
    namespace fs = std::filesystem;
    SceneSource s;
    const std::string& path = o.scene_path;
    std::error_code ec;
    const std::string partial = path + ".tmp";
    if (fs::is_regular_file(path, ec) && io::is_hdf5(path)) {
        s.text = stored_scene(path, path, s.events_cap);
        s.from_result_file = true;
    } else if (!fs::exists(path, ec) && o.resume && fs::is_regular_file(partial, ec)) {
        // Killed while creating FILE.h5: only FILE.h5.tmp is there. Its scene was written first.
        // A .tmp killed before its /events group reached the disk keeps the default cap.
        try {
            s.text = stored_scene(partial, partial, s.events_cap);
        } catch (const ConfigError&) {
            throw ConfigError("SCENE", path, "a scene file, or a result file to continue",
                              "no such file; " + partial + " (left by a run killed while creating it) holds no "
                              "readable scene: run the scene file again");
        }
        s.from_result_file = true;
        s.from_partial = true;
    } else {
        std::string why;
        if (!io::read_scene_text(path, s.text, why))
            throw ConfigError("SCENE", path, "a readable TOML scene file, or a result file FILE.h5 with --resume", why);
        s.origin = path;
    }
    if (s.from_result_file) s.origin = path + ":scene";
    s.out = !o.out.empty() ? o.out : s.from_result_file ? path : default_output_path(path);
    return s;
}

}  // namespace tribomc::ensemble
