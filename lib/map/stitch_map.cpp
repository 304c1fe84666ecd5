#include "map/stitch_map.hpp"

#include "error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace iseam {

bool StitchWave::copies_only() const {
    for (size_t r = 0; r < dst.size(); ++r)
        if (offsets[r + 1] - offsets[r] != 1 || weights[offsets[r]] != 1.0f) return false;
    return true;
}

uint64_t fnv1a64(const uint8_t* data, size_t size) {
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < size; ++i) {
        h ^= data[i];
        h *= 1099511628211ull;
    }
    return h;
}

void validate_stitch_map(const StitchMap& map) {
    const auto bad = ISEAM_STATUS_INVALID_STITCH_MAP;
    ISEAM_CHECK(map.filter >= ISEAM_FILTER_NEAREST && map.filter <= ISEAM_FILTER_BICUBIC, bad,
                "stitch map: unknown filter %d", int(map.filter));
    ISEAM_CHECK(map.width >= 1 && map.height >= 1 && map.width <= ISEAM_MAX_ATLAS_SIDE && map.height <= ISEAM_MAX_ATLAS_SIDE, bad,
                "stitch map: atlas size %ux%u out of range (1 to %u per side)", map.width, map.height,
                ISEAM_MAX_ATLAS_SIDE);
    ISEAM_CHECK(!map.levels.empty() && map.levels.size() <= ISEAM_MAX_STITCH_LEVELS, bad,
                "stitch map: %zu levels (1 to %u are accepted)", map.levels.size(), ISEAM_MAX_STITCH_LEVELS);
    for (size_t l = 0; l < map.levels.size(); ++l) {
        const StitchLevel& level = map.levels[l];
        const uint32_t w = std::max(1u, map.width >> l), h = std::max(1u, map.height >> l);
        ISEAM_CHECK(level.width == w && level.height == h, bad, "stitch map: level %zu is %ux%u, expected %ux%u", l,
                    level.width, level.height, w, h);
        const uint64_t n = uint64_t(w) * h;
        // The wave writing each texel, to check that each is written once and
        // the sources against the wave that writes them: a dense table where
        // it costs less than 8 bytes per written texel over the level, else
        // (dst, wave) pairs sorted by dst and searched (levels up to 65536^2
        // texels).
        size_t rows = 0;
        for (const StitchWave& wave : level.waves) rows += wave.dst.size();
        const bool dense = n <= 8 * uint64_t(rows) + 4096;
        vector<uint32_t> writer(dense ? n : 0, UINT32_MAX);
        vector<std::pair<uint32_t, uint32_t>> written;
        for (size_t k = 0; k < level.waves.size(); ++k) {
            const StitchWave& wave = level.waves[k];
            ISEAM_CHECK(wave.offsets.size() == wave.dst.size() + 1, bad,
                        "stitch map: level %zu wave %zu has %zu offsets for %zu rows", l, k, wave.offsets.size(),
                        wave.dst.size());
            ISEAM_CHECK(wave.offsets[0] == 0 && wave.offsets.back() == wave.src.size() &&
                            wave.weights.size() == wave.src.size(),
                        bad, "stitch map: level %zu wave %zu has inconsistent term counts", l, k);
            for (size_t r = 0; r < wave.dst.size(); ++r) {
                ISEAM_CHECK(wave.offsets[r] < wave.offsets[r + 1], bad,
                            "stitch map: level %zu wave %zu row %zu has no terms or decreasing offsets", l, k, r);
                ISEAM_CHECK(wave.offsets[r + 1] - wave.offsets[r] <= ISEAM_MAX_ROW_TERMS, bad,
                            "stitch map: level %zu wave %zu row %zu has %u terms, at most %u are accepted", l, k, r,
                            wave.offsets[r + 1] - wave.offsets[r], ISEAM_MAX_ROW_TERMS);
                ISEAM_CHECK(wave.dst[r] < n, bad, "stitch map: level %zu wave %zu row %zu writes texel %u >= %llu",
                            l, k, r, wave.dst[r], (unsigned long long)n);
                if (dense) {
                    uint32_t& by = writer[wave.dst[r]];
                    ISEAM_CHECK(by == UINT32_MAX, bad, "stitch map: level %zu writes texel %u twice (waves %u and %zu)",
                                l, wave.dst[r], by, k);
                    by = uint32_t(k);
                } else {
                    written.emplace_back(wave.dst[r], uint32_t(k));
                }
            }
            for (size_t t = 0; t < wave.src.size(); ++t) {
                ISEAM_CHECK(wave.src[t] < n, bad, "stitch map: level %zu wave %zu term %zu reads texel %u >= %llu", l,
                            k, t, wave.src[t], (unsigned long long)n);
                ISEAM_CHECK(std::isfinite(wave.weights[t]), bad,
                            "stitch map: level %zu wave %zu term %zu has a non-finite weight", l, k, t);
            }
        }
        if (dense) {
            for (size_t k = 0; k < level.waves.size(); ++k)
                for (uint32_t s : level.waves[k].src)
                    ISEAM_CHECK(writer[s] == UINT32_MAX || writer[s] < k, bad,
                                "stitch map: level %zu wave %zu reads texel %u, which wave %u writes", l, k, s,
                                writer[s]);
        } else {
            if (!std::is_sorted(written.begin(), written.end())) std::sort(written.begin(), written.end());
            for (size_t i = 1; i < written.size(); ++i)
                ISEAM_CHECK(written[i].first != written[i - 1].first, bad,
                            "stitch map: level %zu writes texel %u twice (waves %u and %u)", l, written[i].first,
                            written[i - 1].second, written[i].second);
            for (size_t k = 0; k < level.waves.size(); ++k)
                for (uint32_t s : level.waves[k].src) {
                    auto it = std::lower_bound(written.begin(), written.end(), std::make_pair(s, 0u));
                    ISEAM_CHECK(it == written.end() || it->first != s || it->second < k, bad,
                                "stitch map: level %zu wave %zu reads texel %u, which wave %u writes", l, k, s,
                                it == written.end() ? 0u : it->second);
                }
        }
    }
}

namespace {

struct Writer {
    vector<uint8_t> out;
    void u32(uint32_t v) {
        for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
    }
    void u64(uint64_t v) {
        for (int i = 0; i < 8; ++i) out.push_back(uint8_t(v >> (8 * i)));
    }
    void u32s(const vector<uint32_t>& v) {
        for (uint32_t x : v) u32(x);
    }
    void f32s(const vector<float>& v) {
        for (float x : v) {
            uint32_t bits;
            std::memcpy(&bits, &x, 4);
            u32(bits);
        }
    }
};

struct Reader {
    const uint8_t* data;
    size_t size, pos = 0;
    void need(uint64_t bytes, const char* what) {
        ISEAM_CHECK(bytes <= size - pos, ISEAM_STATUS_INVALID_STITCH_MAP,
                    "stitch map truncated: %s needs %llu bytes at offset %zu, %zu left", what,
                    (unsigned long long)bytes, pos, size - pos);
    }
    uint32_t u32(const char* what) {
        need(4, what);
        uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v |= uint32_t(data[pos + i]) << (8 * i);
        pos += 4;
        return v;
    }
    void u32s(vector<uint32_t>& v, uint64_t count, const char* what) {
        need(count * 4, what);
        v.resize(count);
        for (auto& x : v) x = u32(what);
    }
    void f32s(vector<float>& v, uint64_t count, const char* what) {
        need(count * 4, what);
        v.resize(count);
        for (auto& x : v) {
            uint32_t bits = u32(what);
            std::memcpy(&x, &bits, 4);
        }
    }
};

const char kMagic[8] = {'I', 'S', 'E', 'A', 'M', 'S', 'M', '\0'};

}  // namespace

vector<uint8_t> serialize_stitch_map(const StitchMap& map) {
    Writer w;
    w.out.insert(w.out.end(), kMagic, kMagic + 8);
    w.u32(kStitchMapVersion);
    w.u32(uint32_t(map.filter));
    w.u32(map.width);
    w.u32(map.height);
    w.u32(uint32_t(map.levels.size()));
    for (const StitchLevel& level : map.levels) {
        w.u32(level.width);
        w.u32(level.height);
        w.u32(uint32_t(level.waves.size()));
        for (const StitchWave& wave : level.waves) {
            w.u32(uint32_t(wave.dst.size()));
            w.u32(uint32_t(wave.src.size()));
            w.u32s(wave.dst);
            w.u32s(wave.offsets);
            w.u32s(wave.src);
            w.f32s(wave.weights);
        }
    }
    w.u64(fnv1a64(w.out.data(), w.out.size()));
    return std::move(w.out);
}

StitchMap deserialize_stitch_map(const uint8_t* data, size_t size) {
    const auto bad = ISEAM_STATUS_INVALID_STITCH_MAP;
    ISEAM_CHECK(size >= 8 + 6 * 4 + 8, bad, "stitch map truncated: %zu bytes", size);
    ISEAM_CHECK(std::memcmp(data, kMagic, 8) == 0, bad, "not a stitch map (bad magic)");
    uint64_t stored = 0;
    for (int i = 0; i < 8; ++i) stored |= uint64_t(data[size - 8 + i]) << (8 * i);
    Reader r{data, size - 8, 8};
    const uint32_t version = r.u32("version");
    ISEAM_CHECK(version == kStitchMapVersion, bad, "stitch map format version %u, this library reads %u", version,
                kStitchMapVersion);
    StitchMap map;
    map.filter = iseam_filter(r.u32("filter"));
    map.width = r.u32("width");
    map.height = r.u32("height");
    const uint32_t levels = r.u32("levels");
    ISEAM_CHECK(levels >= 1 && levels <= ISEAM_MAX_STITCH_LEVELS, bad, "stitch map: %u levels (1 to %u are accepted)",
                levels, ISEAM_MAX_STITCH_LEVELS);
    for (uint32_t l = 0; l < levels; ++l) {
        StitchLevel level;
        level.width = r.u32("level width");
        level.height = r.u32("level height");
        const uint32_t waves = r.u32("wave count");
        // Each wave takes at least 12 bytes: refuse absurd counts before allocating.
        r.need(uint64_t(waves) * 12, "waves");
        for (uint32_t k = 0; k < waves; ++k) {
            StitchWave wave;
            const uint32_t rows = r.u32("row count"), terms = r.u32("term count");
            r.u32s(wave.dst, rows, "dst");
            r.u32s(wave.offsets, uint64_t(rows) + 1, "offsets");
            r.u32s(wave.src, terms, "src");
            r.f32s(wave.weights, terms, "weights");
            level.waves.push_back(std::move(wave));
        }
        map.levels.push_back(std::move(level));
    }
    ISEAM_CHECK(r.pos == r.size, bad, "stitch map: %zu trailing bytes before the checksum", r.size - r.pos);
    ISEAM_CHECK(fnv1a64(data, size - 8) == stored, bad, "stitch map checksum mismatch (file corrupted)");
    validate_stitch_map(map);
    return map;
}

}  // namespace iseam
