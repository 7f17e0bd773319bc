// Drawn in place of a material whose programs are still being built (the editor builds them in
// the background at start, as Unity and Unreal do): a quiet grey, brighter where the surface
// faces the camera, so that the scene's shapes read while the real shaders arrive.
Shader "Loom/Placeholder" {
    SubShader {
        Pass {
            Tags { "LightMode" = "Base" }
            GLSLPROGRAM
            #include "Loom.glsl"
            #ifdef VERTEX
            out vec3 worldPos;
            out vec3 worldNormal;
            void main() {
                worldPos = loom_objectToWorld(loom_Position);
                worldNormal = loom_normalToWorld(loom_Normal);
                gl_Position = loom_worldToClip(worldPos);
            }
            #endif
            #ifdef FRAGMENT
            in vec3 worldPos;
            in vec3 worldNormal;
            out vec4 fragColor;
            void main() {
                vec3 toCamera = normalize(loom_CameraPos - worldPos);
                float facing = abs(dot(normalize(worldNormal), toCamera));
                fragColor = vec4(vec3(0.04 + 0.10 * facing), 1.0);
            }
            #endif
            ENDGLSL
        }
    }
}
