#version 330 core
// Grid lines fade out toward the rim so the floor has no hard edge.
in vec3 v_world_pos;

uniform vec3 u_color;
uniform vec3 u_center;
uniform float u_radius;

out vec4 frag_color;

void main() {
    float r = length(v_world_pos.xz - u_center.xz) / u_radius;
    float alpha = 0.38 * (1.0 - smoothstep(0.35, 1.0, r));
    frag_color = vec4(u_color, alpha);
}
