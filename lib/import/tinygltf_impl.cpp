// The tinygltf implementation, compiled into skinbake itself rather than taken from Debian's
// libtinygltf.so: Assimp's dependency libdraco exports its own, differently configured copy of
// the tinygltf symbols, and whichever library loads first serves both (seen as "one or more FS
// callback not set" and crashes in the glTF importer once Assimp was linked in). Definitions in
// the executable always win over shared libraries, so this copy is the one every call reaches.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
