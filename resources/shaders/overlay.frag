#version 330 core
// Flat colour with the batch's opacity; points come out round.
in vec3 v_color;

uniform float u_alpha;
uniform int u_round_points;

out vec4 frag_color;

void main() {
    if (u_round_points == 1) {
        vec2 d = gl_PointCoord - vec2(0.5);
        if (dot(d, d) > 0.25) {
            discard;
        }
    }
    frag_color = vec4(v_color, u_alpha);
}
