#version 330 core
// The hull (THESIS §2: the surface the audience sees), lit in eye space.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;    // the mesh's vertex colour (or the neutral clay)

uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;

out vec3 v_normal;     // eye space
out vec3 v_eye_pos;    // eye space
out vec3 v_color;

void main() {
    vec4 eye_pos = u_model_view * vec4(a_position, 1.0);
    v_eye_pos = eye_pos.xyz;
    v_color = a_color;
    v_normal = u_normal_matrix * a_normal;
    gl_Position = u_projection * eye_pos;
}
