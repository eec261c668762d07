#version 330 core
// Map points: position, observation count and normal; coloured by height, normal or count.
layout(location = 0) in vec3 position;
layout(location = 1) in float count;
layout(location = 2) in vec3 normal;

uniform mat4 mvp;
uniform int color_mode;      // 0 height, 1 normal, 2 observation count, 3 uniform colour,
                             // 4 confidence (in `count`, 0 .. 1)
uniform vec2 height_range;   // metres: z mapped to the ends of the ramp
uniform float max_count;     // count mapped to the top of the ramp (log scale)
uniform vec3 uniform_color;
uniform float point_size;    // pixels

out vec3 v_color;

// A compact rainbow ramp (blue - cyan - green - yellow - red) over t in [0, 1].
vec3 Ramp(float t) {
  t = clamp(t, 0.0, 1.0);
  return clamp(vec3(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)),
               0.0, 1.0);
}

void main() {
  gl_Position = mvp * vec4(position, 1.0);
  gl_PointSize = point_size;
  if (color_mode == 0) {
    v_color = Ramp((position.z - height_range.x) / max(1e-6, height_range.y - height_range.x));
  } else if (color_mode == 1) {
    v_color = 0.5 + 0.5 * normalize(normal + vec3(1e-9));
  } else if (color_mode == 2) {
    v_color = Ramp(log(max(count, 1.0)) / log(max(max_count, 2.0)));
  } else if (color_mode == 4) {
    v_color = Ramp(count);
  } else {
    v_color = uniform_color;
  }
}
