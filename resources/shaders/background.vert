#version 330 core
// One triangle that covers the screen; no vertex buffer needed (gl_VertexID 0..2).
out float v_height;  // 0 at the bottom edge, 1 at the top

void main() {
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    vec2 ndc = corner * 2.0 - 1.0;
    v_height = corner.y;
    gl_Position = vec4(ndc, 0.999, 1.0);
}
