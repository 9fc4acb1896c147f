//! Descriptor set layouts, pools and writes.

use ash::vk;

use crate::error::{Result, VkContext};

/// One binding of a set layout: its number, type and the stages that read it.
pub type Binding = (u32, vk::DescriptorType, vk::ShaderStageFlags);

/// `N` storage buffers at bindings 0 to N − 1, all read by `stages`.
pub const fn storage_buffers<const N: usize>(stages: vk::ShaderStageFlags) -> [Binding; N] {
    let mut bindings = [(0, vk::DescriptorType::STORAGE_BUFFER, stages); N];
    let mut i = 0;
    while i < N {
        bindings[i].0 = i as u32;
        i += 1;
    }
    bindings
}

/// Creates a descriptor set layout.
pub fn set_layout(device: &ash::Device, bindings: &[Binding]) -> Result<vk::DescriptorSetLayout> {
    let bindings: Vec<_> = bindings
        .iter()
        .map(|&(binding, ty, stages)| {
            vk::DescriptorSetLayoutBinding::default()
                .binding(binding)
                .descriptor_type(ty)
                .descriptor_count(1)
                .stage_flags(stages)
        })
        .collect();
    let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
    // SAFETY: a valid create info.
    unsafe { device.create_descriptor_set_layout(&info, None) }.vk("vkCreateDescriptorSetLayout")
}

/// Creates a pool with room for `sets` sets of `bindings` each.
pub fn pool(device: &ash::Device, bindings: &[Binding], sets: u32) -> Result<vk::DescriptorPool> {
    let mut sizes: Vec<vk::DescriptorPoolSize> = Vec::new();
    for &(_, ty, _) in bindings {
        match sizes.iter_mut().find(|s| s.ty == ty) {
            Some(size) => size.descriptor_count += sets,
            None => sizes.push(vk::DescriptorPoolSize { ty, descriptor_count: sets }),
        }
    }
    let info = vk::DescriptorPoolCreateInfo::default().max_sets(sets.max(1)).pool_sizes(&sizes);
    // SAFETY: a valid create info.
    unsafe { device.create_descriptor_pool(&info, None) }.vk("vkCreateDescriptorPool")
}

/// Allocates `count` sets of one layout.
pub fn allocate(
    device: &ash::Device,
    pool: vk::DescriptorPool,
    layout: vk::DescriptorSetLayout,
    count: usize,
) -> Result<Vec<vk::DescriptorSet>> {
    let layouts = vec![layout; count];
    let info = vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(&layouts);
    // SAFETY: the pool was sized for these sets.
    unsafe { device.allocate_descriptor_sets(&info) }.vk("vkAllocateDescriptorSets")
}

/// What one binding of a set points at.
pub enum Resource {
    /// A uniform buffer, whole.
    UniformBuffer(vk::Buffer),
    /// A storage buffer, whole.
    StorageBuffer(vk::Buffer),
    /// A storage image in `GENERAL` layout.
    StorageImage(vk::ImageView),
    /// A storage texel buffer: a buffer's texel view ([`crate::vk::memory::Buffer::texels`]).
    TexelBuffer(vk::BufferView),
    /// A sampled image in `SHADER_READ_ONLY_OPTIMAL` layout with its sampler.
    SampledImage(vk::ImageView, vk::Sampler),
    /// A sampled depth view in `DEPTH_STENCIL_READ_ONLY_OPTIMAL` layout with its sampler.
    SampledDepth(vk::ImageView, vk::Sampler),
}

/// Points the bindings of `set` at `resources` (binding number, resource).
pub fn write(device: &ash::Device, set: vk::DescriptorSet, resources: &[(u32, Resource)]) {
    let buffers: Vec<_> = resources
        .iter()
        .map(|(_, r)| match r {
            Resource::UniformBuffer(buffer) | Resource::StorageBuffer(buffer) => {
                [vk::DescriptorBufferInfo { buffer: *buffer, offset: 0, range: vk::WHOLE_SIZE }]
            }
            _ => [vk::DescriptorBufferInfo::default()],
        })
        .collect();
    let images: Vec<_> = resources
        .iter()
        .map(|(_, r)| match r {
            Resource::StorageImage(view) => [vk::DescriptorImageInfo {
                sampler: vk::Sampler::null(),
                image_view: *view,
                image_layout: vk::ImageLayout::GENERAL,
            }],
            Resource::SampledImage(view, sampler) => [vk::DescriptorImageInfo {
                sampler: *sampler,
                image_view: *view,
                image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            }],
            Resource::SampledDepth(view, sampler) => [vk::DescriptorImageInfo {
                sampler: *sampler,
                image_view: *view,
                image_layout: vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
            }],
            Resource::UniformBuffer(_) | Resource::StorageBuffer(_) | Resource::TexelBuffer(_) => {
                [vk::DescriptorImageInfo::default()]
            }
        })
        .collect();
    let texels: Vec<_> = resources
        .iter()
        .map(|(_, r)| match r {
            Resource::TexelBuffer(view) => [*view],
            _ => [vk::BufferView::null()],
        })
        .collect();
    let writes: Vec<_> = resources
        .iter()
        .enumerate()
        .map(|(i, (binding, resource))| {
            let write = vk::WriteDescriptorSet::default().dst_set(set).dst_binding(*binding);
            match resource {
                Resource::UniformBuffer(_) => write
                    .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                    .buffer_info(&buffers[i]),
                Resource::StorageBuffer(_) => write
                    .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                    .buffer_info(&buffers[i]),
                Resource::StorageImage(_) => {
                    write.descriptor_type(vk::DescriptorType::STORAGE_IMAGE).image_info(&images[i])
                }
                Resource::TexelBuffer(_) => write
                    .descriptor_type(vk::DescriptorType::STORAGE_TEXEL_BUFFER)
                    .texel_buffer_view(&texels[i]),
                Resource::SampledImage(..) | Resource::SampledDepth(..) => write
                    .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                    .image_info(&images[i]),
            }
        })
        .collect();
    // SAFETY: every handle is valid and not in use by a pending command buffer (the caller
    // updates sets only when the device is idle or the set is new).
    unsafe { device.update_descriptor_sets(&writes, &[]) };
}

/// A pass's own descriptor set with its layout and pool: the common case of one set that is
/// rewritten (on resize) but never reallocated.
pub struct OwnedSet {
    /// The layout.
    pub layout: vk::DescriptorSetLayout,
    pool: vk::DescriptorPool,
    /// The set.
    pub set: vk::DescriptorSet,
}

impl OwnedSet {
    /// Creates the layout, a pool for one set, and the set.
    pub fn new(device: &ash::Device, bindings: &[Binding]) -> Result<Self> {
        let layout = set_layout(device, bindings)?;
        let mut owned =
            OwnedSet { layout, pool: vk::DescriptorPool::null(), set: vk::DescriptorSet::null() };
        let made = pool(device, bindings, 1).and_then(|p| {
            owned.pool = p;
            allocate(device, p, layout, 1)
        });
        match made {
            Ok(sets) => {
                owned.set = sets[0];
                Ok(owned)
            }
            Err(e) => {
                owned.destroy(device);
                Err(e)
            }
        }
    }

    /// Destroys the pool (freeing the set) and the layout.
    pub fn destroy(&self, device: &ash::Device) {
        // SAFETY: created by `new` on this device; null handles are ignored.
        unsafe {
            device.destroy_descriptor_pool(self.pool, None);
            device.destroy_descriptor_set_layout(self.layout, None);
        }
    }
}
