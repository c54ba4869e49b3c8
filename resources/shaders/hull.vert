#version 330 core
// The hull (THESIS §2: the surface the audience sees), lit in eye space.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;

out vec3 v_normal;     // eye space
out vec3 v_eye_pos;    // eye space

void main() {
    vec4 eye_pos = u_model_view * vec4(a_position, 1.0);
    v_eye_pos = eye_pos.xyz;
    v_normal = u_normal_matrix * a_normal;
    gl_Position = u_projection * eye_pos;
}
