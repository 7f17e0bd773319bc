// The editor's selection outline: a flat color, drawn as wireframe over the scene.
Shader "Loom/Outline" {
    Properties {
        _Color ("Color", Color) = (1, 0.55, 0.1, 1)
    }
    SubShader {
        Pass {
            Tags { "LightMode" = "Always" }
            ZWrite Off
            ZTest LEqual
            Cull Off
            GLSLPROGRAM
            #include "Loom.glsl"
            uniform vec4 _Color;
            #ifdef VERTEX
            void main() { gl_Position = loom_worldToClip(loom_objectToWorld(loom_Position)); }
            #endif
            #ifdef FRAGMENT
            out vec4 c;
            void main() { c = _Color; }
            #endif
            ENDGLSL
        }
    }
}
