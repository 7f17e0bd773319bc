// A textured Blinn-Phong shader with every property type, a Category and two passes.
Shader "Test/Glossy" {
    Properties {
        _Color ("Main Color", Color) = (1, 0.5, 0.25, 1)
        _SpecColor ("Specular Color", Color) = (0.5, 0.5, 0.5)
        _Shininess ("Shininess", Range(0.01, 1)) = 0.078
        _Gloss ("Gloss", Float) = -1.5e-1
        _Steps ("Steps", Int) = 4
        _Dir ("Direction", Vector) = (0, 1, 0, 0)
        _Scale ("Scale", Vector) = (2, 3)
        _MainTex ("Base (RGB) Gloss (A)", 2D) = "white" {}
        _BumpMap ("Normal Map", 2D) = "bump"
        _Env ("Environment", Cube) = "black" { }
    }
    /* Both passes share ZWrite On and the Geometry queue. */
    Category {
        ZWrite On
        Tags { "RenderType" = "Opaque" }
        SubShader {
            Tags { "Queue" = "Geometry" }
            Pass {
                Name "BASE"
                Tags { "LightMode" = "Base" }
                Cull Back
                GLSLPROGRAM
                #include "corpus_lighting.glsl"
                #ifdef VERTEX
                layout(location = 0) in vec3 aPosition;
                void main() { gl_Position = vec4(aPosition, 1.0); }
                #endif
                #ifdef FRAGMENT
                out vec4 fragColor;
                void main() { fragColor = ambient(); }
                #endif
                ENDGLSL
            }
            Pass {
                Tags { "LightMode" = "Light" }
                Blend One One
                ZWrite Off
                ZTest LEqual
                GLSLPROGRAM
                #pragma multi_compile POINT SPOT DIRECTIONAL
                #pragma multi_compile_fragment SHADOW NOSHADOW
                #pragma multi_compile _ HDR
                #include "corpus_lighting.glsl"
                #if defined(VERTEX)
                layout(location = 0) in vec3 aPosition;
                void main() { gl_Position = vec4(aPosition, 1.0); }
                #endif
                #if defined(FRAGMENT)
                out vec4 fragColor;
                void main() { fragColor = ambient() * attenuation(); }
                #endif
                ENDGLSL
            }
        }
    }
    Fallback "Loom/VertexLit"
}
