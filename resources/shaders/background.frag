#version 330 core
// A quiet vertical gradient behind the puppet.
in float v_height;

uniform vec3 u_top_color;
uniform vec3 u_bottom_color;

out vec4 frag_color;

void main() {
    frag_color = vec4(mix(u_bottom_color, u_top_color, smoothstep(0.0, 1.0, v_height)), 1.0);
}
