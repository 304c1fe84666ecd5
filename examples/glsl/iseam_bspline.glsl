// iseam — the quadratic and cubic B-spline texture lookups of DESIGN §2, in
// GLSL (#version 130 or later; GLSL ES 3.00 too), exactly as lib/tools/sampler.cpp
// defines them, so an engine samples what iseam stitched for. See README.md
// here for the texel convention and sRGB.
//
// Bind the atlas with GL_NEAREST filtering (texelFetch ignores it anyway) and
// no mipmaps for these lookups. uv: the atlas UVs of iseam (hardware
// convention, v = 0 at the bottom row, as OpenGL uploads rows bottom-up when
// the image's top row is uploaded last; flip v if your loader uploads row 0 of
// the file first). Out-of-range texels are clamped to the edge, as in the
// library.

// Texel (i, j) clamped to the texture, as lib/tools/sampler.cpp's texel_value().
vec4 iseam_texel(sampler2D tex, ivec2 ij) {
    ivec2 size = textureSize(tex, 0);
    return texelFetch(tex, clamp(ij, ivec2(0), size - 1), 0);
}

// Biquadratic: texels at cell centres (i + ½, j + ½). In texel space
// t = uv * size, with g = fract(t) and i0 = floor(t), texels i0-1, i0, i0+1
// weigh ½(1-g)², ½ + g(1-g), ½g² along each axis.
vec4 iseam_sample_biquadratic(sampler2D tex, vec2 uv) {
    vec2 t = uv * vec2(textureSize(tex, 0));
    vec2 i0 = floor(t), g = t - i0, h = 1.0 - g;
    vec2 w0 = 0.5 * h * h, w1 = 0.5 + g * h, w2 = 0.5 * g * g;
    ivec2 b = ivec2(i0);
    vec4 sum = vec4(0.0);
    for (int y = 0; y < 3; ++y) {
        float wy = y == 0 ? w0.y : (y == 1 ? w1.y : w2.y);
        vec4 row = vec4(0.0);
        for (int x = 0; x < 3; ++x) {
            float wx = x == 0 ? w0.x : (x == 1 ? w1.x : w2.x);
            row += wx * iseam_texel(tex, b + ivec2(x - 1, y - 1));
        }
        sum += wy * row;
    }
    return sum;
}

// Bicubic: texels on integer points (i, j). In texel space t = uv * size - ½,
// with g = fract(t) and i0 = floor(t), texels i0-1 .. i0+2 weigh
// (1-g)³/6, (3g³ - 6g² + 4)/6, (-3g³ + 3g² + 3g + 1)/6, g³/6 along each axis.
vec4 iseam_sample_bicubic(sampler2D tex, vec2 uv) {
    vec2 t = uv * vec2(textureSize(tex, 0)) - 0.5;
    vec2 i0 = floor(t), g = t - i0, h = 1.0 - g;
    vec2 g2 = g * g, g3 = g2 * g;
    vec2 w0 = h * h * h / 6.0;
    vec2 w1 = (3.0 * g3 - 6.0 * g2 + 4.0) / 6.0;
    vec2 w2 = (-3.0 * g3 + 3.0 * g2 + 3.0 * g + 1.0) / 6.0;
    vec2 w3 = g3 / 6.0;
    ivec2 b = ivec2(i0);
    vec4 sum = vec4(0.0);
    for (int y = 0; y < 4; ++y) {
        float wy = y == 0 ? w0.y : (y == 1 ? w1.y : (y == 2 ? w2.y : w3.y));
        vec4 row = vec4(0.0);
        for (int x = 0; x < 4; ++x) {
            float wx = x == 0 ? w0.x : (x == 1 ? w1.x : (x == 2 ? w2.x : w3.x));
            row += wx * iseam_texel(tex, b + ivec2(x - 1, y - 1));
        }
        sum += wy * row;
    }
    return sum;
}
