// A small effect for the material corpus: one of each property type and a keyword set.
Shader "Test/ÿ" {
    Properties {
        _Color ("Color", Color) = (1, 1, 1, 1)
        _Shininess ("Shininess", Range(0.01, 1)) = 0.5
        _Scale ("Scale", Float) = 1
        _Offset ("Offset", Vector) = (0, 0, 0, 0)
        _MainTex ("Base", 2D) = "white"
        _Env ("Environment", Cube) = "black"
    }
    SubShader {
        Pass {
            Tags { "LightMode" = "Base" }
            GLSLPROGRAM
            #pragma multi_compile SHADOW NOSHADOW
            #ifdef VERTEX
            layout(location = 0) in vec3 aPosition;
            void main() { gl_Position = vec4(aPosition, 1.0); }
            #endif
            #ifdef FRAGMENT
            uniform vec4 _Color;
            layout(location = 0) out vec4 fragColor;
            void main() { fragColor = _Color; }
            #endif
            ENDGLSL
        }
    }
}
