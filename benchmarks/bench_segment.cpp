// Firewall segmentation benchmark (not a test): for every mesh in the GPP
// folder (default: ISEAM_SHARED_GPP_DIR from the build, else ../shared/gpp)
// and two generated models, the median time
// of segment_surface() over REPEAT runs (wall and CPU: the CPU time is the
// steadier figure on a shared machine), the region count, the fix-up rounds,
// and the region sizes (facets: smallest, mean, largest). Mesh reading and
// connectivity are outside the timing.
//
//   bench_segment [--repeat N] [--gpp DIR] [--regions K] [--facets-per-region N]
#include "build/input.hpp"
#include "io/mesh_io.hpp"
#include "build/segment.hpp"

#include "common/models.h"

#include <dirent.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

using namespace iseam;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void row(const iseam::string& name, const Mesh& mesh, const SegmentOptions& o, int repeat) {
    Connectivity conn = build_connectivity(mesh);
    iseam::vector<double> times, cpu;
    Segmentation s;
    for (int r = 0; r < repeat; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        std::clock_t c0 = std::clock();
        s = segment_surface(mesh, conn, o, Progress(nullptr, nullptr));
        cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
        times.push_back(seconds_since(t0));
    }
    std::sort(times.begin(), times.end());
    std::sort(cpu.begin(), cpu.end());
    iseam::vector<size_t> n(s.regions, 0);
    for (uint32_t r : s.facet_region) ++n[r];
    size_t lo = n.empty() ? 0 : *std::min_element(n.begin(), n.end());
    size_t hi = n.empty() ? 0 : *std::max_element(n.begin(), n.end());
    double mean = s.regions ? double(mesh.facet_count()) / double(s.regions) : 0.0;
    std::printf("| %-34s | %8zu | %8.1f | %8.1f | %7zu | %6zu | %8zu | %6zu / %7.1f / %6zu |\n", name.c_str(),
                mesh.facet_count(), 1e3 * times[times.size() / 2], 1e3 * cpu[cpu.size() / 2], s.regions, s.fixup_rounds, s.non_disk_regions, lo,
                mean, hi);
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    int repeat = 3;
#ifdef ISEAM_SHARED_GPP_DIR
    iseam::string dir = ISEAM_SHARED_GPP_DIR;
#else
    iseam::string dir = "../shared/gpp";
#endif
    SegmentOptions o;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--gpp") && i + 1 < argc) dir = argv[++i];
        else if (!std::strcmp(argv[i], "--regions") && i + 1 < argc) o.regions = uint32_t(std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--facets-per-region") && i + 1 < argc)
            o.facets_per_region = uint32_t(std::atoi(argv[++i]));
        else {
            std::fprintf(stderr, "usage: %s [--repeat N] [--gpp DIR] [--regions K] [--facets-per-region N]\n", argv[0]);
            return 2;
        }
    }
    std::printf("| %-34s | %8s | %8s | %8s | %7s | %6s | %8s | %-25s |\n", "mesh", "facets", "wall ms", "cpu ms",
                "regions", "rounds", "non-disk", "facets/region min/mean/max");
    std::printf("|%s|%s|%s|%s|%s|%s|%s|%s|\n", iseam::string(36, '-').c_str(), iseam::string(10, '-').c_str(),
                iseam::string(10, '-').c_str(), iseam::string(10, '-').c_str(), iseam::string(9, '-').c_str(),
                iseam::string(8, '-').c_str(),
                iseam::string(10, '-').c_str(), iseam::string(27, '-').c_str());
    try {
        model_mesh m;
        if (model_cube_sphere(64, &m) == 0) row("cube_sphere(64)", mesh_from_desc(model_desc(&m)), o, repeat);
        model_free(&m);
        if (model_torus(256, 96, &m) == 0) row("torus(256, 96)", mesh_from_desc(model_desc(&m)), o, repeat);
        model_free(&m);

        iseam::vector<iseam::string> files;
        if (DIR* d = opendir(dir.c_str())) {
            while (dirent* e = readdir(d)) {
                iseam::string f = e->d_name;
                if (f.find(".obj") != iseam::string::npos) files.push_back(f);
            }
            closedir(d);
        } else {
            std::fprintf(stderr, "bench_segment: no folder %s, generated models only\n", dir.c_str());
        }
        std::sort(files.begin(), files.end());
        for (const iseam::string& f : files) row(f, io::read_mesh(dir + "/" + f), o, repeat);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_segment: %s\n", e.what());
        return 1;
    }
    return 0;
}
