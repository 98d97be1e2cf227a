# cmake -DSPIRV=in.spv -DOUTPUT=out.cpp -DSYMBOL=name -P embed_spirv.cmake
# Writes the SPIR-V binary as `const std::uint32_t ratslam::engine::vulkan::spirv::<name>[]`
# and `<name>_words` (SPIR-V is a stream of little-endian 32-bit words).
file(READ "${SPIRV}" hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR remainder "${hex_length} % 8")
if(hex_length EQUAL 0 OR NOT remainder EQUAL 0)
  message(FATAL_ERROR "${SPIRV}: not a SPIR-V binary (${hex_length} hex digits)")
endif()
# bytes b0 b1 b2 b3 -> word 0xb3b2b1b0, eight words a line
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," words "${hex}")
string(REGEX REPLACE "(0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,)"
       "\\1\n" words "${words}")
get_filename_component(source_name "${SPIRV}" NAME)
file(WRITE "${OUTPUT}.tmp"
"// Generated from ${source_name} by engine/vulkan/embed_spirv.cmake: do not edit.
#include <cstddef>
#include <cstdint>

namespace ratslam::engine::vulkan::spirv {
extern const std::uint32_t ${SYMBOL}[];
extern const std::size_t ${SYMBOL}_words;
const std::uint32_t ${SYMBOL}[] = {
${words}
};
const std::size_t ${SYMBOL}_words = sizeof(${SYMBOL}) / sizeof(${SYMBOL}[0]);
}  // namespace ratslam::engine::vulkan::spirv
")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
