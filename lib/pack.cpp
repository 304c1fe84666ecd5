// Stage 7 (DESIGN §4.7): a first packer — skyline, bottom-left, on boxes.
#include "pack.hpp"

#include "error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace iseam {

namespace {

struct Segment {
    int64_t x, y, w;
};

// Packs in a strip of the given width; returns the height used.
int64_t skyline(const std::vector<Rect>& boxes, const std::vector<uint32_t>& order, int64_t width,
                std::vector<Rect>& placed) {
    std::vector<Segment> sky{{0, 0, width}};
    int64_t top = 0;
    placed.assign(boxes.size(), Rect{});
    for (uint32_t id : order) {
        const Rect& b = boxes[id];
        // Lowest y where the box fits starting at each segment; leftmost on ties.
        size_t best = SIZE_MAX;
        int64_t best_y = INT64_MAX;
        for (size_t s = 0; s < sky.size(); ++s) {
            if (sky[s].x + b.w > width) break;
            int64_t y = 0, covered = 0;
            for (size_t t = s; covered < b.w; ++t) {
                y = std::max(y, sky[t].y);
                covered = sky[t].x + sky[t].w - sky[s].x;
                if (y >= best_y) break;
            }
            if (y < best_y) best_y = y, best = s;
        }
        const int64_t x = sky[best].x;
        placed[id] = {x, best_y, b.w, b.h};
        top = std::max(top, best_y + b.h);
        // Replace the covered part of the skyline by one segment at the box's top.
        std::vector<Segment> next;
        next.reserve(sky.size() + 2);
        bool inserted = false;
        for (const Segment& s : sky) {
            const int64_t s0 = s.x, s1 = s.x + s.w;
            if (s1 <= x || s0 >= x + b.w) {
                next.push_back(s);
                continue;
            }
            if (s0 < x) next.push_back({s0, s.y, x - s0});
            if (!inserted) next.push_back({x, best_y + b.h, b.w}), inserted = true;
            if (s1 > x + b.w) next.push_back({x + b.w, s.y, s1 - (x + b.w)});
        }
        // Merge neighbours at the same height.
        sky.clear();
        for (const Segment& s : next) {
            if (!sky.empty() && sky.back().y == s.y && sky.back().x + sky.back().w == s.x) sky.back().w += s.w;
            else sky.push_back(s);
        }
    }
    return top;
}

}  // namespace

Packing pack_boxes(const std::vector<Rect>& boxes, uint32_t max_size) {
    int64_t area = 0, widest = 1;
    for (const Rect& b : boxes) {
        area += b.w * b.h;
        widest = std::max(widest, b.w);
    }
    std::vector<uint32_t> order(boxes.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        if (boxes[a].h != boxes[b].h) return boxes[a].h > boxes[b].h;
        if (boxes[a].w != boxes[b].w) return boxes[a].w > boxes[b].w;
        return a < b;
    });
    // Try a few strip widths around the square root of the area and keep the
    // smallest atlas (ties: the squarer one).
    Packing best;
    int64_t best_area = INT64_MAX, best_side = INT64_MAX;
    const double root = std::sqrt(double(area));
    for (double factor : {0.9, 1.0, 1.1, 1.25}) {
        int64_t width = std::max<int64_t>(widest, int64_t(std::ceil(root * factor)));
        width = std::min<int64_t>(width, std::max<int64_t>(widest, max_size));
        std::vector<Rect> placed;
        int64_t height = skyline(boxes, order, width, placed);
        // The packer's strip may be wider than what it used.
        int64_t used = 0;
        for (const Rect& r : placed) used = std::max(used, r.x + r.w);
        const int64_t side = std::max(used, height);
        if (used * height < best_area || (used * height == best_area && side < best_side)) {
            best_area = used * height;
            best_side = side;
            best.width = uint32_t(std::min<int64_t>(used, UINT32_MAX));
            best.height = uint32_t(std::min<int64_t>(height, UINT32_MAX));
            best.placed = std::move(placed);
        }
    }
    if (best.width > max_size || best.height > max_size) {
        // Fall back to the widest strip allowed before giving up.
        std::vector<Rect> placed;
        int64_t height = skyline(boxes, order, std::max<int64_t>(widest, max_size), placed);
        if (widest <= max_size && height <= int64_t(max_size)) {
            best.width = max_size;
            int64_t used = 0;
            for (const Rect& r : placed) used = std::max(used, r.x + r.w);
            best.width = uint32_t(used);
            best.height = uint32_t(height);
            best.placed = std::move(placed);
        } else {
            fail(ISEAM_STATUS_LIMIT_EXCEEDED,
                 format("the atlas needs %lldx%lld texels (widest chart %lld), more than the maximum size %u; "
                        "lower the scale or raise the maximum size",
                        (long long)best.width, (long long)std::max<int64_t>(best.height, height),
                        (long long)widest, max_size));
        }
    }
    return best;
}

}  // namespace iseam
