#version 330 core
// Rig gizmos drawn flat: lines, points and translucent bands with a colour per vertex.
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec3 a_color;

uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform float u_point_size;

out vec3 v_color;

void main() {
    v_color = a_color;
    gl_PointSize = u_point_size;
    gl_Position = u_projection * u_model_view * vec4(a_position, 1.0);
}
