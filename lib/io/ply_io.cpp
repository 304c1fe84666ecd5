// PLY, every variant the library reads (see ply_io.hpp).
#include "io/ply_io.hpp"

#include "atomic_file.hpp"
#include "error.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace iseam::io {

using istringstream = std::basic_istringstream<char, std::char_traits<char>, Allocator<char>>;

namespace {

struct Property {
    string name, type;       // scalar type, or the item type of a list
    string count_type;       // empty: not a list
};

struct Element {
    string name;
    uint64_t count = 0;
    vector<Property> properties;
};

struct Header {
    enum Format { Ascii, Little, Big } format = Ascii;
    vector<Element> elements;
    size_t data_start = 0;  // byte offset of the first element
};

int type_size(const string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
}

Header parse_header(const string& path, const string& data) {
    Header h;
    size_t pos = 0, line_no = 0;
    auto next_line = [&](string& line) {
        if (pos >= data.size()) return false;
        const size_t end = data.find('\n', pos);
        line = data.substr(pos, end == string::npos ? string::npos : end - pos);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        pos = end == string::npos ? data.size() : end + 1;
        ++line_no;
        return true;
    };
    string line;
    ISEAM_CHECK(next_line(line) && line == "ply", ISEAM_STATUS_INVALID_MESH, "%s:1: not a PLY file (no 'ply' magic)",
                path.c_str());
    while (next_line(line)) {
        istringstream in(line);
        string word;
        in >> word;
        if (word == "end_header") {
            h.data_start = pos;
            return h;
        }
        if (word == "format") {
            string f;
            in >> f;
            ISEAM_CHECK(f == "ascii" || f == "binary_little_endian" || f == "binary_big_endian",
                        ISEAM_STATUS_INVALID_MESH, "%s:%zu: unknown PLY format '%s'", path.c_str(), line_no, f.c_str());
            h.format = f == "ascii" ? Header::Ascii : f == "binary_little_endian" ? Header::Little : Header::Big;
        } else if (word == "element") {
            Element e;
            string count;
            in >> e.name >> count;
            char* end = nullptr;
            errno = 0;
            if (!count.empty() && count[0] >= '0' && count[0] <= '9') e.count = std::strtoull(count.c_str(), &end, 10);
            ISEAM_CHECK(!in.fail() && end && *end == '\0' && errno == 0, ISEAM_STATUS_INVALID_MESH,
                        "%s:%zu: malformed element line (a name and a count): '%s'", path.c_str(), line_no,
                        line.c_str());
            // Every item of an element with properties takes at least a byte.
            ISEAM_CHECK(e.count <= data.size(), ISEAM_STATUS_INVALID_MESH,
                        "%s:%zu: element %s has %llu items, more than the file's %zu bytes hold", path.c_str(),
                        line_no, e.name.c_str(), (unsigned long long)e.count, data.size());
            h.elements.push_back(e);
        } else if (word == "property") {
            ISEAM_CHECK(!h.elements.empty(), ISEAM_STATUS_INVALID_MESH, "%s:%zu: property before any element",
                        path.c_str(), line_no);
            Property p;
            string t;
            in >> t;
            if (t == "list") in >> p.count_type >> p.type >> p.name;
            else p.type = t, in >> p.name;
            ISEAM_CHECK(!in.fail() && type_size(p.type) > 0 && (p.count_type.empty() || type_size(p.count_type) > 0),
                        ISEAM_STATUS_INVALID_MESH, "%s:%zu: malformed or unknown property '%s'", path.c_str(), line_no,
                        line.c_str());
            h.elements.back().properties.push_back(p);
        }
    }
    fail(ISEAM_STATUS_INVALID_MESH, format("%s: PLY header has no 'end_header'", path.c_str()));
}

// Values in file order, whatever the format.
class Values {
public:
    Values(const string& path, const string& data, const Header& h)
        : path_(path), data_(data), format_(h.format), pos_(h.data_start), text_(data.substr(h.data_start)) {}
    double next(const string& type, const char* what) {
        if (format_ == Header::Ascii) {
            double v;
            text_ >> v;
            ISEAM_CHECK(!text_.fail(), ISEAM_STATUS_INVALID_MESH, "%s: %s: missing or malformed number", path_.c_str(),
                        what);
            return v;
        }
        const int n = type_size(type);
        ISEAM_CHECK(pos_ + size_t(n) <= data_.size(), ISEAM_STATUS_INVALID_MESH, "%s: %s: file ends early",
                    path_.c_str(), what);
        unsigned char b[8];
        std::memcpy(b, data_.data() + pos_, size_t(n));
        pos_ += size_t(n);
        const bool little = format_ == Header::Little;
        uint64_t u = 0;
        for (int k = 0; k < n; ++k) u |= uint64_t(b[little ? k : n - 1 - k]) << (8 * k);
        if (type == "float" || type == "float32") {
            float f;
            const uint32_t w = uint32_t(u);
            std::memcpy(&f, &w, 4);
            return f;
        }
        if (type == "double" || type == "float64") {
            double d;
            std::memcpy(&d, &u, 8);
            return d;
        }
        const bool is_signed = type == "char" || type == "int8" || type == "short" || type == "int16" ||
                               type == "int" || type == "int32";
        if (is_signed && n < 8 && (u >> (8 * n - 1)) & 1) return double(int64_t(u) - (int64_t(1) << (8 * n)));
        return double(u);
    }

private:
    const string& path_;
    const string& data_;
    Header::Format format_;
    size_t pos_;
    istringstream text_;
};

string read_all(const string& path) {
    const vector<uint8_t> bytes = read_whole_file(path.c_str());
    return string(bytes.begin(), bytes.end());
}

// The vertex property names of a UV pair, as PLY writers spell them.
int vertex_uv_axis(const string& name) {
    static const char* const u[] = {"u", "s", "texture_u", "texture_s"};
    static const char* const v[] = {"v", "t", "texture_v", "texture_t"};
    for (int k = 0; k < 4; ++k) {
        if (name == u[k]) return 0;
        if (name == v[k]) return 1;
    }
    return -1;
}

}  // namespace

Mesh read_ply(const string& path) {
    const string data = read_all(path);
    const Header h = parse_header(path, data);
    Values values(path, data, h);
    Mesh m;
    vector<uint32_t> sizes;
    vector<double> vertex_uvs;  // 2 per vertex, when the vertices carry them
    bool face_uvs = false, vertex_has_uv = false;
    for (const Element& e : h.elements)
        for (const Property& p : e.properties) {
            if (e.name == "face" && p.name == "texcoord" && !p.count_type.empty()) face_uvs = true;
            if (e.name == "vertex" && p.count_type.empty() && vertex_uv_axis(p.name) >= 0) vertex_has_uv = true;
        }
    for (const Element& e : h.elements) {
        const bool vertex = e.name == "vertex", face = e.name == "face";
        ISEAM_CHECK(!vertex || e.count == 0 || !e.properties.empty(), ISEAM_STATUS_INVALID_MESH, "%s: vertices without properties",
                    path.c_str());
        for (uint64_t i = 0; i < e.count && !e.properties.empty(); ++i) {
            double xyz[3] = {0, 0, 0}, uv[2] = {0, 0};
            int have = 0, have_uv = 0;
            vector<double> indices, texcoords;
            const string what = format("%s %llu", e.name.c_str(), (unsigned long long)i);
            for (const Property& p : e.properties) {
                if (!p.count_type.empty()) {
                    const double n = values.next(p.count_type, what.c_str());
                    ISEAM_CHECK(n >= 0 && n <= 1e6, ISEAM_STATUS_INVALID_MESH, "%s: %s: list of %g items",
                                path.c_str(), what.c_str(), n);
                    vector<double> items(static_cast<size_t>(n));
                    for (double& v : items) v = values.next(p.type, what.c_str());
                    if (face && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = std::move(items);
                    else if (face && p.name == "texcoord") texcoords = std::move(items);
                    continue;
                }
                const double v = values.next(p.type, what.c_str());
                if (vertex && p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z')
                    xyz[p.name[0] - 'x'] = v, have |= 1 << (p.name[0] - 'x');
                if (vertex && vertex_uv_axis(p.name) >= 0)
                    uv[vertex_uv_axis(p.name)] = v, have_uv |= 1 << vertex_uv_axis(p.name);
            }
            if (vertex) {
                ISEAM_CHECK(have == 7, ISEAM_STATUS_INVALID_MESH, "%s: %s has no x, y and z", path.c_str(),
                            what.c_str());
                m.positions.insert(m.positions.end(), xyz, xyz + 3);
                if (vertex_has_uv && !face_uvs) {
                    ISEAM_CHECK(have_uv == 3, ISEAM_STATUS_INVALID_MESH, "%s: %s has only one of its two texture "
                                "coordinates", path.c_str(), what.c_str());
                    vertex_uvs.insert(vertex_uvs.end(), uv, uv + 2);
                }
            } else if (face) {
                ISEAM_CHECK(indices.size() >= 3, ISEAM_STATUS_INVALID_MESH, "%s: %s has %zu corners", path.c_str(),
                            what.c_str(), indices.size());
                ISEAM_CHECK(!face_uvs || texcoords.size() == 2 * indices.size(), ISEAM_STATUS_INVALID_MESH,
                            "%s: %s: texcoord has %zu values for %zu corners (2 per corner)", path.c_str(),
                            what.c_str(), texcoords.size(), indices.size());
                for (double v : indices) {
                    ISEAM_CHECK(v >= 0 && v < double(UINT32_MAX), ISEAM_STATUS_INVALID_MESH,
                                "%s: %s: vertex index %g out of range", path.c_str(), what.c_str(), v);
                    m.corners.push_back(uint32_t(v));
                }
                m.uvs.insert(m.uvs.end(), texcoords.begin(), texcoords.end());
                sizes.push_back(uint32_t(indices.size()));
            }
        }
    }
    ISEAM_CHECK(!sizes.empty(), ISEAM_STATUS_INVALID_MESH, "%s: no faces", path.c_str());
    if (vertex_has_uv && !face_uvs) {  // each corner carries its vertex's UV
        m.uvs.reserve(2 * m.corners.size());
        for (uint32_t v : m.corners) {
            ISEAM_CHECK(v < m.vertex_count(), ISEAM_STATUS_INVALID_MESH, "%s: vertex index %u out of range (%zu vertices)",
                        path.c_str(), v, m.vertex_count());
            m.uvs.push_back(vertex_uvs[2 * size_t(v)]);
            m.uvs.push_back(vertex_uvs[2 * size_t(v) + 1]);
        }
    }
    m.set_facet_sizes(std::move(sizes));
    return m;
}

}  // namespace iseam::io
