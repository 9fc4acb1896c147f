#version 460
// Writes nothing but the stencil (the pipeline's colour write mask is 0).

void main() {
}
