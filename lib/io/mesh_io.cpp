// Mesh files (DESIGN §4.1). OBJ has its own reader so that every error names
// "file:line", PLY its own too (io/ply_io.cpp: OpenMesh's crashes on malformed
// headers, found by tests/fuzz); OFF and OM go through OpenMesh, whose vertex and face counts
// are checked against the file's own header, because OpenMesh silently
// duplicates vertices at non-manifold ("complex") edges and drops faces it
// cannot insert (DESIGN §9).
#include "io/mesh_io.hpp"

#include "error.hpp"
#include "io/gltf_io.hpp"
#include "io/ply_io.hpp"

#include "atomic_file.hpp"

// OpenMesh's VectorT default constructor leaves its elements uninitialised on
// purpose; GCC then warns inside OpenMesh's property containers at -O2
// (clang has no such warning).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <zlib.h>

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <string_view>

namespace iseam::io {
namespace {

// ------------------------------------------------------------------ helpers

string lower(string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool ends_with(const string& s, const char* suffix) {
    const size_t n = std::strlen(suffix);
    return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

// Fails with ISEAM_STATUS_IO_ERROR unless path names a readable regular file,
// so that "missing" and "a directory" are told apart from "malformed".
void require_readable_file(const string& path) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0)
        fail(ISEAM_STATUS_IO_ERROR, format("%s: cannot open: %s", path.c_str(), std::strerror(errno)));
    ISEAM_CHECK(!S_ISDIR(st.st_mode), ISEAM_STATUS_IO_ERROR, "%s: cannot read: is a directory", path.c_str());
}

// Printable token for error messages: at most 40 bytes, control bytes as '?'.
string show(std::string_view token) {
    string s(token.substr(0, 40));
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    if (token.size() > 40) s += "...";
    return s;
}

// ------------------------------------------------------------------ OBJ

// Reads a plain or gzip-compressed file line by line through zlib (gzread
// handles both transparently). Lines are returned without the '\n'; NUL bytes
// survive, so binary data can be recognised instead of being cut short.
class LineReader {
public:
    explicit LineReader(const string& path) : path_(path) {
        require_readable_file(path);
        file_ = gzopen(path.c_str(), "rb");
        if (!file_) fail(ISEAM_STATUS_IO_ERROR, format("%s: cannot open: %s", path.c_str(), std::strerror(errno)));
        gzbuffer(file_, 1u << 17);
        buf_.resize(1u << 20);
    }
    ~LineReader() {
        if (file_) gzclose(file_);
    }
    LineReader(const LineReader&) = delete;
    LineReader& operator=(const LineReader&) = delete;

    // Next line into *line; false at the end of the file.
    bool next(std::string_view* line) {
        for (;;) {
            const char* nl = static_cast<const char*>(std::memchr(buf_.data() + begin_, '\n', end_ - begin_));
            if (nl) {
                const size_t n = size_t(nl - (buf_.data() + begin_));
                *line = std::string_view(buf_.data() + begin_, n);
                begin_ += n + 1;
                return true;
            }
            if (eof_) {
                if (begin_ == end_) return false;
                *line = std::string_view(buf_.data() + begin_, end_ - begin_);
                begin_ = end_;
                return true;
            }
            fill();
        }
    }

private:
    void fill() {
        if (begin_ > 0) {
            std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
            end_ -= begin_;
            begin_ = 0;
        }
        if (end_ == buf_.size()) buf_.resize(buf_.size() * 2);  // a line longer than the buffer
        const size_t room = std::min<size_t>(buf_.size() - end_, 1u << 30);
        const int n = gzread(file_, buf_.data() + end_, unsigned(room));
        if (n < 0) {
            int code = 0;
            const char* msg = gzerror(file_, &code);
            if (code == Z_ERRNO)
                fail(ISEAM_STATUS_IO_ERROR, format("%s: read failed: %s", path_.c_str(), std::strerror(errno)));
            fail(ISEAM_STATUS_INVALID_MESH, format("%s: corrupt compressed data: %s", path_.c_str(), msg));
        }
        if (n == 0) {
            int code = Z_OK;
            gzerror(file_, &code);
            // Z_BUF_ERROR: the input ended in the middle of a gzip stream.
            ISEAM_CHECK(code != Z_BUF_ERROR, ISEAM_STATUS_INVALID_MESH, "%s: truncated compressed file",
                        path_.c_str());
            eof_ = true;
        }
        end_ += size_t(n);
    }

    string path_;
    gzFile file_ = nullptr;
    vector<char> buf_;
    size_t begin_ = 0, end_ = 0;
    bool eof_ = false;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Splits a line into whitespace-separated tokens, one at a time.
struct Tokens {
    std::string_view rest;
    bool next(std::string_view* token) {
        size_t i = 0;
        while (i < rest.size() && is_space(rest[i])) ++i;
        if (i == rest.size()) return false;
        size_t j = i;
        while (j < rest.size() && !is_space(rest[j])) ++j;
        *token = rest.substr(i, j - i);
        rest = rest.substr(j);
        return true;
    }
};

// Statements of the OBJ specification that carry nothing a GPP mesh needs.
bool ignored_statement(std::string_view k) {
    static const char* const names[] = {"vn", "vp", "o", "g", "s", "usemtl", "mtllib", "l", "p", "cstype", "deg",
                                        "bmat", "step", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp",
                                        "end", "con", "mg", "bevel", "c_interp", "d_interp", "lod", "maplib", "usemap",
                                        "shadow_obj", "trace_obj", "ctech", "stech"};
    for (const char* n : names)
        if (k == n) return true;
    return false;
}

class ObjParser {
public:
    explicit ObjParser(const string& path) : path_(path) {}

    Mesh parse() {
        LineReader reader(path_);
        std::string_view line;
        while (reader.next(&line)) {
            ++line_no_;
            parse_line(line);
        }
        ISEAM_CHECK(line_no_ > 0, ISEAM_STATUS_INVALID_MESH, "%s: empty file (no faces)", path_.c_str());
        ISEAM_CHECK(!facet_sizes_.empty(), ISEAM_STATUS_INVALID_MESH,
                    "%s:%zu: end of file and no faces (empty, truncated or not an OBJ file)", path_.c_str(),
                    line_no_);
        if (faces_with_uv_ > 0 && faces_with_uv_ < facet_sizes_.size())
            fail(ISEAM_STATUS_INVALID_MESH,
                 format("%s:%zu: face has no texture coordinates, but other faces do (first on line %zu); every "
                        "face needs v/vt corners",
                        path_.c_str(), first_line_without_uv_, first_line_with_uv_));
        Mesh mesh;
        mesh.positions = std::move(positions_);
        mesh.corners = std::move(corners_);
        if (colors_.size() == mesh.positions.size()) mesh.colors = std::move(colors_);  // every vertex coloured
        if (faces_with_uv_ > 0) {
            mesh.uvs.resize(corner_uv_.size() * 2);
            for (size_t c = 0; c < corner_uv_.size(); ++c) {
                mesh.uvs[2 * c] = texcoords_[2 * size_t(corner_uv_[c])];
                mesh.uvs[2 * c + 1] = texcoords_[2 * size_t(corner_uv_[c]) + 1];
            }
        }
        mesh.set_facet_sizes(std::move(facet_sizes_));
        return mesh;
    }

private:
    [[noreturn]] void error(const string& what) const {
        fail(ISEAM_STATUS_INVALID_MESH, format("%s:%zu: %s", path_.c_str(), line_no_, what.c_str()));
    }

    void parse_line(std::string_view line) {
        if (line_no_ == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // UTF-8 byte order mark
        for (char c : line) {
            const unsigned char u = static_cast<unsigned char>(c);
            if ((u < 0x20 && !is_space(c)) || u == 0x7f) error("binary data, not a text OBJ file");
        }
        Tokens tokens{line};
        std::string_view keyword;
        if (!tokens.next(&keyword) || keyword[0] == '#') return;
        if (keyword == "v") parse_vertex(tokens);
        else if (keyword == "vt") parse_texcoord(tokens);
        else if (keyword == "f") parse_face(tokens);
        else if (keyword == "vn") ++normal_count_;  // counted only to check v//vn indices
        else if (!ignored_statement(keyword)) error(format("unknown statement '%s'", show(keyword).c_str()));
    }

    double number(std::string_view token, const char* what) const {
        const char* first = token.data();
        const char* last = token.data() + token.size();
        if (first != last && *first == '+') ++first;  // from_chars takes no '+'
        double value = 0;
        const auto r = std::from_chars(first, last, value);
        if (r.ec == std::errc::result_out_of_range)
            error(format("%s '%s' is out of the range of a double", what, show(token).c_str()));
        if (r.ec != std::errc() || r.ptr != last || first == last)
            error(format("malformed number '%s' in %s", show(token).c_str(), what));
        if (!std::isfinite(value)) error(format("%s is NaN or Inf ('%s')", what, show(token).c_str()));
        return value;
    }

    void parse_vertex(Tokens& tokens) {
        double xyz[3];
        size_t n = 0;
        std::string_view t;
        while (tokens.next(&t)) {
            if (t[0] == '#') break;
            const double value = number(t, "vertex position");
            if (n < 3) xyz[n] = value;  // w is read for validity, then dropped
            else if (n < 6) rgb_[n - 3] = value;  // "x y z r g b": per-vertex colour
            ++n;
        }
        if (n != 3 && n != 4 && n != 6 && n != 7)
            error(format("vertex with %zu numbers (expected x y z, x y z w or x y z r g b)", n));
        ISEAM_CHECK(positions_.size() / 3 < std::numeric_limits<uint32_t>::max(), ISEAM_STATUS_LIMIT_EXCEEDED,
                    "%s:%zu: more than 2^32 - 1 vertices", path_.c_str(), line_no_);
        positions_.insert(positions_.end(), xyz, xyz + 3);
        if (n == 6) colors_.insert(colors_.end(), {float(rgb_[0]), float(rgb_[1]), float(rgb_[2])});
    }

    void parse_texcoord(Tokens& tokens) {
        double uv[2] = {0, 0};  // a missing v defaults to 0 (OBJ specification)
        size_t n = 0;
        std::string_view t;
        while (tokens.next(&t)) {
            if (t[0] == '#') break;
            const double value = number(t, "texture coordinate");
            if (n < 2) uv[n] = value;
            ++n;
        }
        if (n < 1 || n > 3) error(format("texture coordinate with %zu numbers (expected u v)", n));
        ISEAM_CHECK(texcoords_.size() / 2 < std::numeric_limits<uint32_t>::max(), ISEAM_STATUS_LIMIT_EXCEEDED,
                    "%s:%zu: more than 2^32 - 1 texture coordinates", path_.c_str(), line_no_);
        texcoords_.push_back(uv[0]);
        texcoords_.push_back(uv[1]);
    }

    // An OBJ index: 1-based, or negative = relative to the end of the list so
    // far (-1 is the last one). Returns the 0-based index.
    uint32_t index(std::string_view text, std::string_view corner, size_t count, const char* what) const {
        if (text.empty()) error(format("malformed face corner '%s' (empty %s index)", show(corner).c_str(), what));
        size_t i = 0;
        const bool negative = text[0] == '-';
        if (text[0] == '-' || text[0] == '+') ++i;
        if (i == text.size()) error(format("malformed %s index '%s'", what, show(text).c_str()));
        uint64_t value = 0;
        for (; i < text.size(); ++i) {
            const char c = text[i];
            if (c < '0' || c > '9') error(format("malformed %s index '%s'", what, show(text).c_str()));
            value = value * 10 + uint64_t(c - '0');
            if (value > (uint64_t(1) << 40)) error(format("%s index '%s' out of range", what, show(text).c_str()));
        }
        if (value == 0) error(format("%s index 0 (OBJ indices start at 1)", what));
        if (negative) {
            if (value > count)
                error(format("%s index -%llu out of range (%zu defined so far)", what, (unsigned long long)value,
                             count));
            return uint32_t(count - value);
        }
        if (value > count)
            error(format("%s index %llu out of range (%zu defined so far)", what, (unsigned long long)value, count));
        return uint32_t(value - 1);
    }

    void parse_face(Tokens& tokens) {
        const size_t first_corner = corners_.size();
        std::string_view t;
        int face_has_uv = -1;  // unknown until the first corner
        while (tokens.next(&t)) {
            if (t[0] == '#') break;
            // v, v/vt, v/vt/vn or v//vn
            const size_t s1 = t.find('/');
            const std::string_view v = t.substr(0, s1);
            std::string_view vt, vn;
            bool has_vt = false;
            if (s1 != std::string_view::npos) {
                const std::string_view rest = t.substr(s1 + 1);
                const size_t s2 = rest.find('/');
                vt = rest.substr(0, s2);
                has_vt = !vt.empty();
                if (s2 != std::string_view::npos) {
                    vn = rest.substr(s2 + 1);
                    if (vn.empty() || vn.find('/') != std::string_view::npos)
                        error(format("malformed face corner '%s'", show(t).c_str()));
                } else if (!has_vt) {
                    error(format("malformed face corner '%s' (nothing after '/')", show(t).c_str()));
                }
            }
            corners_.push_back(index(v, t, positions_.size() / 3, "vertex"));
            if (has_vt) corner_uv_.push_back(index(vt, t, texcoords_.size() / 2, "texture coordinate"));
            if (!vn.empty()) index(vn, t, normal_count_, "normal");
            if (face_has_uv == -1) face_has_uv = has_vt;
            else if (face_has_uv != int(has_vt))
                error("face mixes corners with and without texture coordinates");
        }
        const size_t n = corners_.size() - first_corner;
        if (n < 3) error(format("face with %zu vertices (at least 3 needed)", n));
        ISEAM_CHECK(n <= std::numeric_limits<uint32_t>::max() && corners_.size() < std::numeric_limits<uint32_t>::max(),
                    ISEAM_STATUS_LIMIT_EXCEEDED, "%s:%zu: too many corners", path_.c_str(), line_no_);
        facet_sizes_.push_back(uint32_t(n));
        if (face_has_uv == 1) {
            if (faces_with_uv_++ == 0) first_line_with_uv_ = line_no_;
        } else if (first_line_without_uv_ == 0) {
            first_line_without_uv_ = line_no_;
        }
    }

    string path_;
    size_t line_no_ = 0;
    vector<double> positions_, texcoords_;
    vector<float> colors_;  // 3 per vertex given as "v x y z r g b"
    double rgb_[3] = {0, 0, 0};
    vector<uint32_t> corners_, corner_uv_, facet_sizes_;
    size_t normal_count_ = 0;
    size_t faces_with_uv_ = 0, first_line_with_uv_ = 0, first_line_without_uv_ = 0;
};

// --------------------------------------------------------- PLY, OFF, OM

// Vertex and face counts as written in the file's header.
struct HeaderCounts {
    uint64_t vertices = 0, faces = 0;
};

vector<unsigned char> read_prefix(const string& path, size_t limit) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) fail(ISEAM_STATUS_IO_ERROR, format("%s: cannot open: %s", path.c_str(), std::strerror(errno)));
    vector<unsigned char> data(limit);
    const size_t n = std::fread(data.data(), 1, limit, f);
    const bool bad = std::ferror(f) != 0;
    std::fclose(f);
    ISEAM_CHECK(!bad, ISEAM_STATUS_IO_ERROR, "%s: read failed", path.c_str());
    data.resize(n);
    return data;
}

// Whitespace tokens of a text header, '#' comments skipped, with the byte
// offset just past each token.
struct HeaderTokens {
    const vector<unsigned char>& data;
    size_t pos = 0;
    bool next(string* token) {
        for (;;) {
            while (pos < data.size() && std::isspace(data[pos])) ++pos;
            if (pos < data.size() && data[pos] == '#') {
                while (pos < data.size() && data[pos] != '\n') ++pos;
                continue;
            }
            break;
        }
        if (pos >= data.size()) return false;
        const size_t start = pos;
        while (pos < data.size() && !std::isspace(data[pos])) ++pos;
        token->assign(reinterpret_cast<const char*>(data.data()) + start, pos - start);
        return true;
    }
};

bool parse_count(const string& s, uint64_t* out) {
    if (s.empty() || s.size() > 12) return false;
    uint64_t v = 0;
    for (char c : s) {
        if (c < '0' || c > '9') return false;
        v = v * 10 + uint64_t(c - '0');
    }
    *out = v;
    return true;
}

// OFF: "[ST][C][N][4][n]OFF", optional dimension (nOFF), then "V F E" in text,
// or after "OFF BINARY" as three 32-bit integers, little-endian as OpenMesh
// writes and reads them.
HeaderCounts off_counts(const string& path) {
    const vector<unsigned char> data = read_prefix(path, 1 << 16);
    HeaderTokens tok{data};
    string kw, t;
    ISEAM_CHECK(tok.next(&kw) && ends_with(kw, "OFF"), ISEAM_STATUS_INVALID_MESH,
                "%s:1: not an OFF file (no OFF keyword)", path.c_str());
    if (kw.find('n') != string::npos) tok.next(&t);  // dimension
    HeaderCounts c;
    const size_t save = tok.pos;
    if (tok.next(&t) && t == "BINARY") {
        size_t p = tok.pos;
        while (p < data.size() && data[p] != '\n') ++p;
        ++p;
        ISEAM_CHECK(p + 8 <= data.size(), ISEAM_STATUS_INVALID_MESH, "%s: truncated OFF header", path.c_str());
        auto le32 = [&](size_t q) {
            return uint64_t(data[q]) | uint64_t(data[q + 1]) << 8 | uint64_t(data[q + 2]) << 16 |
                   uint64_t(data[q + 3]) << 24;
        };
        c.vertices = le32(p);
        c.faces = le32(p + 4);
        return c;
    }
    tok.pos = save;
    string v, f;
    ISEAM_CHECK(tok.next(&v) && tok.next(&f) && parse_count(v, &c.vertices) && parse_count(f, &c.faces),
                ISEAM_STATUS_INVALID_MESH, "%s: malformed OFF header (expected vertex and face counts)",
                path.c_str());
    return c;
}

// OM: "OM", mesh kind, version, then u32 vertex, face and edge counts
// (little-endian, as OpenMesh writes them on every common host).
HeaderCounts om_counts(const string& path) {
    const vector<unsigned char> data = read_prefix(path, 16);
    ISEAM_CHECK(data.size() >= 16 && data[0] == 'O' && data[1] == 'M', ISEAM_STATUS_INVALID_MESH,
                "%s: not an OM file (bad magic or truncated header)", path.c_str());
    auto le32 = [&](size_t q) {
        return uint64_t(data[q]) | uint64_t(data[q + 1]) << 8 | uint64_t(data[q + 2]) << 16 |
               uint64_t(data[q + 3]) << 24;
    };
    HeaderCounts c;
    c.vertices = le32(4);
    c.faces = le32(8);
    return c;
}

struct OMTraits : OpenMesh::DefaultTraits {
    typedef OpenMesh::Vec3d Point;
    typedef OpenMesh::Vec3d Normal;
    typedef OpenMesh::Vec2d TexCoord2D;
};
using OMesh = OpenMesh::PolyMesh_ArrayKernelT<OMTraits>;

// OpenMesh's importer, recording which half-edges and vertices were given a
// texture coordinate: OpenMesh's returned Options do not say so reliably (its
// OM reader sets half-edge texcoords without reporting FaceTexCoord), and the
// properties' default values are uninitialised.
class TrackingImporter : public OpenMesh::IO::ImporterT<OMesh> {
public:
    explicit TrackingImporter(OMesh& mesh) : ImporterT<OMesh>(mesh) {}
    void set_texcoord(OpenMesh::VertexHandle v, const OpenMesh::Vec2f& t) override {
        ImporterT<OMesh>::set_texcoord(v, t);
        mark(vertex_has_uv, v.idx());
    }
    void set_texcoord(OpenMesh::HalfedgeHandle h, const OpenMesh::Vec2f& t) override {
        ImporterT<OMesh>::set_texcoord(h, t);
        mark(halfedge_has_uv, h.idx());
    }
    vector<char> vertex_has_uv, halfedge_has_uv;

private:
    static void mark(vector<char>& flags, int i) {
        if (i < 0) return;
        if (size_t(i) >= flags.size()) flags.resize(size_t(i) + 1, 0);
        flags[size_t(i)] = 1;
    }
};

bool flag(const vector<char>& flags, int i) { return i >= 0 && size_t(i) < flags.size() && flags[size_t(i)]; }

// OpenMesh's reader registry and its console streams are process-wide.
std::mutex g_openmesh_mutex;

// Turns OpenMesh's console output off while it reads ("complex edge" and the
// like become our own error message instead).
class QuietOpenMesh {
public:
    QuietOpenMesh() : err_(omerr().is_enabled()), log_(omlog().is_enabled()), out_(omout().is_enabled()) {
        omerr().disable();
        omlog().disable();
        omout().disable();
    }
    ~QuietOpenMesh() {
        if (err_) omerr().enable();
        if (log_) omlog().enable();
        if (out_) omout().enable();
    }
    QuietOpenMesh(const QuietOpenMesh&) = delete;
    QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

private:
    bool err_, log_, out_;
};

Mesh read_openmesh(const string& path, const string& ext) {
    require_readable_file(path);
    const HeaderCounts header = ext == ".off" ? off_counts(path) : om_counts(path);
    ISEAM_CHECK(header.faces > 0, ISEAM_STATUS_INVALID_MESH, "%s: no faces (the header declares %llu vertices, 0 faces)",
                path.c_str(), (unsigned long long)header.vertices);

    OMesh om;
    om.request_vertex_texcoords2D();
    om.request_halfedge_texcoords2D();
    TrackingImporter importer(om);
    OpenMesh::IO::Options opt = OpenMesh::IO::Options::FaceTexCoord | OpenMesh::IO::Options::VertexTexCoord;
    bool ok;
    {
        std::lock_guard<std::mutex> lock(g_openmesh_mutex);
        QuietOpenMesh quiet;
        ok = OpenMesh::IO::IOManager().read(std::string(path.c_str()), importer, opt);
    }
    ISEAM_CHECK(ok, ISEAM_STATUS_INVALID_MESH, "%s: OpenMesh could not read the file (malformed or truncated)",
                path.c_str());
    const size_t nv = om.n_vertices(), nf = om.n_faces();
    // More vertices than the file has: duplicated at a complex edge or vertex.
    // Fewer faces with all vertices there: dropped because they could not be inserted.
    const bool duplicated = nv > header.vertices;
    const bool dropped = nf < header.faces && nv == header.vertices;
    ISEAM_CHECK(!duplicated && !dropped, ISEAM_STATUS_INVALID_MESH,
                "%s: non-manifold mesh: the file has %llu vertices and %llu faces, OpenMesh made %zu vertices and %zu "
                "faces of them (it duplicates vertices at non-manifold edges or vertices, and drops faces it cannot "
                "insert)",
                path.c_str(), (unsigned long long)header.vertices, (unsigned long long)header.faces, nv, nf);
    ISEAM_CHECK(nv == header.vertices && nf == header.faces, ISEAM_STATUS_INVALID_MESH,
                "%s: malformed or truncated: the header declares %llu vertices and %llu faces, OpenMesh read %zu "
                "vertices and %zu faces",
                path.c_str(), (unsigned long long)header.vertices, (unsigned long long)header.faces, nv, nf);

    Mesh mesh;
    mesh.positions.reserve(nv * 3);
    for (size_t v = 0; v < nv; ++v) {
        const OMesh::Point& p = om.point(OMesh::VertexHandle(int(v)));
        for (int k = 0; k < 3; ++k) {
            ISEAM_CHECK(std::isfinite(p[k]), ISEAM_STATUS_INVALID_MESH, "%s: vertex %zu: position is NaN or Inf",
                        path.c_str(), v);
            mesh.positions.push_back(p[k]);
        }
    }
    // Per-corner (half-edge) coordinates win; per-vertex ones are the fallback.
    const bool face_uv = !importer.halfedge_has_uv.empty();
    const bool vertex_uv = !face_uv && !importer.vertex_has_uv.empty();
    vector<uint32_t> sizes;
    sizes.reserve(nf);
    mesh.corners.reserve(om.n_halfedges() / 2 + nf);
    for (size_t f = 0; f < nf; ++f) {
        // Walk the face boundary by next(): the file's corner order, up to rotation.
        const OMesh::HalfedgeHandle h0 = om.halfedge_handle(OMesh::FaceHandle(int(f)));
        OMesh::HalfedgeHandle h = h0;
        uint32_t n = 0;
        do {
            const OMesh::VertexHandle v = om.to_vertex_handle(h);
            mesh.corners.push_back(uint32_t(v.idx()));
            if (face_uv || vertex_uv) {
                ISEAM_CHECK(face_uv ? flag(importer.halfedge_has_uv, h.idx()) : flag(importer.vertex_has_uv, v.idx()),
                            ISEAM_STATUS_INVALID_MESH,
                            "%s: face %zu, vertex %d has no texture coordinate, but other corners do", path.c_str(), f,
                            v.idx());
                const OMesh::TexCoord2D& t = face_uv ? om.texcoord2D(h) : om.texcoord2D(v);
                ISEAM_CHECK(std::isfinite(t[0]) && std::isfinite(t[1]), ISEAM_STATUS_INVALID_MESH,
                            "%s: face %zu, vertex %d: texture coordinate is NaN or Inf", path.c_str(), f, v.idx());
                mesh.uvs.push_back(t[0]);
                mesh.uvs.push_back(t[1]);
            }
            ++n;
            h = om.next_halfedge_handle(h);
        } while (h != h0);
        sizes.push_back(n);
    }
    mesh.set_facet_sizes(std::move(sizes));
    return mesh;
}

// ------------------------------------------------------------ write OBJ

// Buffered writer onto a FILE* that remembers the first failure's errno.
class Out {
public:
    explicit Out(std::FILE* f) : f_(f) { buf_.reserve(1 << 17); }
    // Every piece we write is far shorter than the scratch buffer.
    void put(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
        char tmp[256];
        va_list args;
        va_start(args, fmt);
        const int n = std::vsnprintf(tmp, sizeof tmp, fmt, args);
        va_end(args);
        ISEAM_CHECK(n >= 0 && size_t(n) < sizeof tmp, ISEAM_STATUS_INTERNAL_ERROR, "write_obj: line too long");
        buf_.append(tmp, size_t(n));
        if (buf_.size() >= (1 << 16)) flush();
    }
    // A space, then the shortest decimal that reads back as exactly v.
    void number(double v) {
        char tmp[32];
        tmp[0] = ' ';
        const std::to_chars_result r = std::to_chars(tmp + 1, tmp + sizeof tmp, v);
        ISEAM_CHECK(r.ec == std::errc(), ISEAM_STATUS_INTERNAL_ERROR, "write_obj: cannot format %g", v);
        buf_.append(tmp, size_t(r.ptr - tmp));
    }
    void flush() {
        if (!buf_.empty() && error_ == 0 && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size())
            error_ = errno ? errno : EIO;
        buf_.clear();
    }
    // Flushes and closes; 0 or the errno of the first failure.
    int close() {
        flush();
        errno = 0;
        if (std::fclose(f_) != 0 && error_ == 0) error_ = errno ? errno : EIO;
        f_ = nullptr;
        return error_;
    }
    ~Out() {
        if (f_) std::fclose(f_);
    }

private:
    std::FILE* f_;
    string buf_;
    int error_ = 0;
};

}  // namespace

Mesh read_mesh(const string& path) {
    const string name = lower(path);
    if (ends_with(name, ".obj") || ends_with(name, ".obj.gz")) return ObjParser(path).parse();
    if (ends_with(name, ".gltf") || ends_with(name, ".glb")) return read_gltf(path);
    if (ends_with(name, ".ply")) return read_ply(path);
    for (const char* ext : {".off", ".om"})
        if (ends_with(name, ext)) return read_openmesh(path, ext);
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    const string ext = dot == string::npos || (slash != string::npos && dot < slash)
                                ? string("(none)")
                                : path.substr(dot);
    fail(ISEAM_STATUS_INVALID_ARGUMENT,
         format("%s: unknown mesh format, extension %s (expected .obj, .obj.gz, .ply, .off, .om, .gltf or .glb)",
                path.c_str(),
                ext.c_str()));
}

void write_obj(const string& path, const Mesh& mesh) {
    AtomicFile file(path);
    errno = 0;
    std::FILE* f = std::fopen(file.temporary().c_str(), "wb");
    if (!f) fail(ISEAM_STATUS_IO_ERROR, format("%s: cannot open for writing: %s", path.c_str(), std::strerror(errno)));
    int error = 0;
    {
        Out out(f);
        out.put("# written by iseam %s\n", iseam_version_string());
        // Every number as the shortest decimal that reads back as the same
        // double: UVs stay exact (a texel centre on a chart border stays on
        // it for a baker that reads doubles and tests inside strictly).
        for (size_t v = 0; v < mesh.vertex_count(); ++v) {
            out.put("v");
            for (int d = 0; d < 3; ++d) out.number(mesh.positions[3 * v + d]);
            out.put("\n");
        }
        const bool uv = mesh.has_uvs();
        if (uv)
            for (size_t c = 0; c < mesh.corner_count(); ++c) {
                out.put("vt");
                out.number(mesh.uvs[2 * c]);
                out.number(mesh.uvs[2 * c + 1]);
                out.put("\n");
            }
        for (size_t fi = 0; fi < mesh.facet_count(); ++fi) {
            out.put("f");
            for (uint32_t c = mesh.facet_offsets[fi]; c < mesh.facet_offsets[fi + 1]; ++c) {
                if (uv) out.put(" %u/%u", mesh.corners[c] + 1, c + 1);
                else out.put(" %u", mesh.corners[c] + 1);
            }
            out.put("\n");
        }
        error = out.close();
    }
    ISEAM_CHECK(error == 0, ISEAM_STATUS_IO_ERROR, "%s: write failed: %s", path.c_str(), std::strerror(error));
    file.commit();
}

}  // namespace iseam::io
