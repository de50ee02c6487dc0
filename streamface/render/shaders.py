"""GLSL programs of the face renderer."""

SURFACE_VS = """
#version 330
uniform mat4 mvp;
uniform mat3 normal_rot;
in vec3 in_pos;
in vec3 in_normal;
in vec3 in_color;
out vec3 v_normal;
out vec3 v_color;
void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    v_normal = normal_rot * in_normal;
    v_color = in_color;
}
"""

SURFACE_FS = """
#version 330
uniform vec3 light_dir;      // toward the light, view space
uniform float ambient;
in vec3 v_normal;
in vec3 v_color;
out vec4 f_color;
void main() {
    vec3 n = normalize(v_normal);
    float diffuse = abs(dot(n, light_dir));          // two-sided
    vec3 h = normalize(light_dir + vec3(0.0, 0.0, 1.0));
    float spec = pow(abs(dot(n, h)), 24.0) * 0.12;
    f_color = vec4(v_color * (ambient + (1.0 - ambient) * diffuse) + spec, 1.0);
}
"""

# The textured surfaces (a target's skin, its eyes and mouth, the backdrop): the
# texture, unlit, and nothing else interpolated (llvmpipe interpolates every varying
# of every fragment: with the lit program's normal and colour it cost 12% more).
TEXTURED_VS = """
#version 330
uniform mat4 mvp;
in vec3 in_pos;
in vec2 in_uv;
out vec2 v_uv;
void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    v_uv = in_uv;
}
"""

TEXTURED_FS = """
#version 330
uniform sampler2D tex;
in vec2 v_uv;
out vec4 f_color;
void main() { f_color = vec4(texture(tex, v_uv).rgb, 1.0); }
"""

LINE_VS = """
#version 330
uniform mat4 mvp;
in vec3 in_pos;
void main() {
    vec4 p = mvp * vec4(in_pos, 1.0);
    p.z -= 0.002 * p.w;                              // draw over the surface it outlines
    gl_Position = p;
}
"""

LINE_FS = """
#version 330
uniform vec3 color;
out vec4 f_color;
void main() { f_color = vec4(color, 1.0); }
"""

BACKGROUND_VS = """
#version 330
uniform vec4 uv_rect;                 // the part of the texture shown: u0, v0, u1, v1
in vec2 in_pos;
out vec2 v_uv;
void main() {
    v_uv = mix(uv_rect.xy, uv_rect.zw, in_pos * 0.5 + 0.5);   // NDC y = -1 is image row 0 (see renderer.py)
    gl_Position = vec4(in_pos, 0.9999, 1.0);
}
"""

BACKGROUND_FS = """
#version 330
uniform sampler2D tex;
in vec2 v_uv;
out vec4 f_color;
void main() { f_color = vec4(texture(tex, v_uv).rgb, 1.0); }
"""

# A photo target's shut-eye layer (`render/shut_layer.py`): the skin around the eyes
# drawn again over itself, fading from the photo (in_uv) to the shut-eye image looked
# up where the skin now lies (in_uv_shut) by in_weight.
SHUT_VS = """
#version 330
uniform mat4 mvp;
in vec3 in_pos;
in vec2 in_uv;
in vec2 in_uv_shut;
in float in_weight;
out vec2 v_uv;
out vec2 v_uv_shut;
out float v_weight;
void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    v_uv = in_uv;
    v_uv_shut = in_uv_shut;
    v_weight = in_weight;
}
"""

SHUT_FS = """
#version 330
uniform sampler2D tex;
uniform sampler2D shut;
in vec2 v_uv;
in vec2 v_uv_shut;
in float v_weight;
out vec4 f_color;
void main() { f_color = vec4(mix(texture(tex, v_uv).rgb, texture(shut, v_uv_shut).rgb, v_weight), 1.0); }
"""
