#version 330 core
// Headlight (from the eye) + key light (fixed in eye space, above-left) + faint rim, so the
// puppet's shape reads from any orbit angle. Two-sided: open meshes show their inside too.
in vec3 v_normal;
in vec3 v_eye_pos;
in vec3 v_color;

uniform vec3 u_key_direction;   // eye space, unit, pointing toward the light

out vec4 frag_color;

void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 to_eye = normalize(-v_eye_pos);
    float head = max(dot(n, to_eye), 0.0);
    float key = max(dot(n, u_key_direction), 0.0);
    vec3 halfway = normalize(u_key_direction + to_eye);
    float specular = pow(max(dot(n, halfway), 0.0), 40.0) * step(0.0, key);
    float rim = pow(1.0 - head, 3.0);

    vec3 color = v_color * (0.10 + 0.42 * head + 0.55 * key)
               + vec3(0.22) * specular
               + vec3(0.10, 0.12, 0.16) * rim;
    frag_color = vec4(pow(clamp(color, 0.0, 1.0), vec3(1.0 / 1.15)), 1.0);
}
