// VulkanSequenceSearch's best and second score on the device (shaders/sequence_reduce.comp):
// one workgroup per searched chunk, pass 0 (each chunk's best) for every chunk, then pass 1
// (each chunk's best outside the window of the overall best). Two pairs per chunk come back.
#include "vulkan/chunk_naming.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct ReducePush {  // shaders/sequence_reduce.comp `Push`
  std::uint32_t group_base;
  std::uint32_t pass_index;
  std::uint32_t chunk;
  std::uint32_t chunks;
  std::uint32_t groups;
  std::uint32_t end_first;
  std::uint32_t count;
  std::uint32_t chunk_first;
  std::uint32_t radius;
  std::uint32_t local_size;
};

}  // namespace

void VulkanSequenceSearch::record_reduction(VkCommandBuffer cmd,
                                            const std::vector<Searched>& searched) {
  const std::uint32_t local = context_->limits().local_size;
  reduce_.reset_sets();
  for (std::uint32_t pass = 0; pass < 2; ++pass) {
    // Pass 0: the search's score writes -> these reads; pass 1: pass 0's pairs -> these reads.
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
    for (std::size_t i = 0; i < searched.size(); ++i) {
      const Searched& s = searched[i];
      Chunk& chunk = chunks_[s.chunk];
      VkDescriptorSet set =
          reduce_.make_set({&chunk.scores.buffer(), &chunk.group_best.buffer(), &partials_});
      ReducePush push{0,
                      pass,
                      static_cast<std::uint32_t>(i),
                      static_cast<std::uint32_t>(searched.size()),
                      static_cast<std::uint32_t>(ceil_div(s.end - s.first, local)),
                      static_cast<std::uint32_t>(s.first),
                      static_cast<std::uint32_t>(s.end - s.first),
                      static_cast<std::uint32_t>(s.chunk * chunk_entries_),
                      static_cast<std::uint32_t>(params_.uniqueness_radius),
                      local};
      reduce_.bind(cmd, set, &push, sizeof(push));
      dispatch_sliced(cmd, reduce_, 1);
    }
  }
}

}  // namespace ratslam::engine::vulkan
