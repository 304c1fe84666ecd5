// The file formats in a build without them (ISEAM_WITH_IO=OFF, issue 17):
// the core library then has no third-party dependency, and every function
// that reads or writes a mesh or image file answers ISEAM_STATUS_UNSUPPORTED
// saying how to get it. Stitch maps (.ism) are the library's own format and
// are read and written in either build.
#include "error.hpp"
#include "io/gltf_io.hpp"
#include "io/image_io.hpp"
#include "io/mesh_io.hpp"

namespace iseam::io {

namespace {

[[noreturn]] void unsupported(const string& path, const char* what) {
    fail(ISEAM_STATUS_UNSUPPORTED,
         format("%s: %s needs the file formats, which this build of iseam leaves out (ISEAM_WITH_IO=OFF); rebuild "
                "with -DISEAM_WITH_IO=ON, or read the file yourself and pass arrays (iseam_atlas_build, iseam_image)",
                path.c_str(), what));
}

}  // namespace

Mesh read_mesh(const string& path) { unsupported(path, "reading a mesh"); }
void write_obj(const string& path, const Mesh&) { unsupported(path, "writing OBJ"); }
Mesh read_gltf(const string& path) { unsupported(path, "reading glTF"); }
void write_gltf(const string& path, const Mesh&, iseam_filter, const string&) {
    unsupported(path, "writing glTF");
}
Image read_image(const string& path) { unsupported(path, "reading an image"); }
void write_image(const string& path, const ImageView&) { unsupported(path, "writing an image"); }
Image read_image_level(const string& path, uint32_t level) {
    unsupported(path, level ? "reading a MIP level" : "reading an image");
}
void write_mip_chain(const string& path, const ImageView*, uint32_t) { unsupported(path, "writing a MIP chain"); }

}  // namespace iseam::io
