//! Buffers and images with their memory: plain structs holding a raw handle, its description
//! and its allocation. The owner destroys them with [`Context::destroy_buffer`] /
//! [`Context::destroy_image`], after the GPU is done with them.

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use crate::error::{Error, Result, VkContext};
use crate::vk::context::Context;
use crate::vk::sync;

/// A buffer and its memory.
pub struct Buffer {
    /// The Vulkan handle.
    pub raw: vk::Buffer,
    /// Size in bytes.
    pub size: u64,
    /// A texel view of the whole buffer ([`Context::texel_view`]; null: none), destroyed with
    /// it.
    pub texels: vk::BufferView,
    allocation: Option<Allocation>,
}

impl Buffer {
    /// The mapped bytes of a host-visible buffer.
    pub fn mapped(&self) -> Option<&[u8]> {
        self.allocation.as_ref()?.mapped_slice().map(|s| &s[..self.size as usize])
    }

    /// The mapped bytes of a host-visible buffer, for writing.
    pub fn mapped_mut(&mut self) -> Option<&mut [u8]> {
        let size = self.size as usize;
        self.allocation.as_mut()?.mapped_slice_mut().map(|s| &mut s[..size])
    }
}

/// What an image is: `ImageDesc::new_2d(format, extent).usage(..)`.
#[derive(Clone, Copy, Debug)]
pub struct ImageDesc {
    /// The format.
    pub format: vk::Format,
    /// The size.
    pub extent: vk::Extent2D,
    /// How it is used.
    pub usage: vk::ImageUsageFlags,
    /// Colour or depth.
    pub aspect: vk::ImageAspectFlags,
}

impl ImageDesc {
    /// A 2D colour image with no usage yet.
    pub fn new_2d(format: vk::Format, extent: vk::Extent2D) -> Self {
        ImageDesc {
            format,
            extent,
            usage: vk::ImageUsageFlags::empty(),
            aspect: vk::ImageAspectFlags::COLOR,
        }
    }

    /// Sets the usage.
    pub fn usage(mut self, usage: vk::ImageUsageFlags) -> Self {
        self.usage = usage;
        self
    }

    /// Sets the aspect (depth images).
    pub fn aspect(mut self, aspect: vk::ImageAspectFlags) -> Self {
        self.aspect = aspect;
        self
    }
}

/// A 2D image, its view and its memory.
pub struct Image {
    /// The Vulkan handle.
    pub raw: vk::Image,
    /// A view of the whole image.
    pub view: vk::ImageView,
    /// What it is.
    pub desc: ImageDesc,
    allocation: Option<Allocation>,
}

impl Image {
    /// The subresource range of the whole image.
    pub fn range(&self) -> vk::ImageSubresourceRange {
        full_range(self.desc.aspect)
    }
}

/// The subresource range of a whole single-mip, single-layer image.
pub fn full_range(aspect: vk::ImageAspectFlags) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange::default().aspect_mask(aspect).level_count(1).layer_count(1)
}

/// What a context's allocator holds ([`Context::memory_in_use`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryInUse {
    /// Live allocations (a buffer's or image's memory each).
    pub allocations: usize,
    /// Their bytes, with the alignment padding each one took where it landed (so the same
    /// allocations may add up to a few bytes more or less in another arrangement).
    pub allocated_bytes: u64,
    /// Memory blocks (`vkAllocateMemory`s) they are sub-allocated from.
    pub blocks: usize,
    /// The blocks' bytes.
    pub capacity_bytes: u64,
}

fn allocation_error(name: &str, e: gpu_allocator::AllocationError) -> Error {
    Error::OutOfMemory { name: name.to_string(), reason: e.to_string() }
}

impl Context {
    /// What the allocator holds now: for watching memory over time (a frame allocates
    /// nothing, so the figures change only with scenes, sizes and styles).
    pub fn memory_in_use(&self) -> MemoryInUse {
        let report = self.allocator().generate_report();
        MemoryInUse {
            allocations: report.allocations.len(),
            allocated_bytes: report.total_allocated_bytes,
            blocks: report.blocks.len(),
            capacity_bytes: report.total_capacity_bytes,
        }
    }

    /// Allocates memory for `requirements`, named for leak reports and error messages.
    fn allocate(
        &self,
        name: &str,
        requirements: vk::MemoryRequirements,
        location: MemoryLocation,
        linear: bool,
    ) -> Result<Allocation> {
        #[cfg(feature = "test-hooks")]
        crate::vk::hooks::allocation(self.device().handle())
            .map_err(|reason| Error::OutOfMemory { name: name.into(), reason: reason.into() })?;
        self.allocator()
            .allocate(&AllocationCreateDesc {
                name,
                requirements,
                location,
                linear,
                allocation_scheme: AllocationScheme::GpuAllocatorManaged,
            })
            .map_err(|e| allocation_error(name, e))
    }

    /// Creates a buffer; `location` says where its memory lives (`CpuToGpu` and `GpuToCpu`
    /// buffers are mapped).
    pub fn create_buffer(
        &self,
        name: &str,
        size: u64,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
    ) -> Result<Buffer> {
        let device = self.device();
        let info = vk::BufferCreateInfo::default()
            .size(size.max(4))
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid create info; on failure the buffer is destroyed before returning.
        unsafe {
            let raw = device.create_buffer(&info, None).vk("vkCreateBuffer")?;
            let requirements = device.get_buffer_memory_requirements(raw);
            let allocation = match self.allocate(name, requirements, location, true) {
                Ok(a) => a,
                Err(e) => {
                    device.destroy_buffer(raw, None);
                    return Err(e);
                }
            };
            let buffer =
                Buffer { raw, size, texels: vk::BufferView::null(), allocation: Some(allocation) };
            let memory = buffer.allocation.as_ref().map(|a| (a.memory(), a.offset()));
            if let Some((memory, offset)) = memory {
                if let Err(e) = device.bind_buffer_memory(raw, memory, offset) {
                    self.destroy_buffer(buffer);
                    return Err(Error::Vulkan { call: "vkBindBufferMemory", result: e });
                }
            }
            Ok(buffer)
        }
    }

    /// Destroys a buffer and frees its memory. The GPU must be done with it.
    pub fn destroy_buffer(&self, mut buffer: Buffer) {
        // SAFETY: made by `texel_view` on this device (null is ignored); the GPU is done with it.
        unsafe { self.device().destroy_buffer_view(buffer.texels, None) };
        if let Some(allocation) = buffer.allocation.take() {
            // Freeing can only fail for an allocation of another allocator.
            let _ = self.allocator().free(allocation);
        }
        // SAFETY: created by this device; the caller guarantees the GPU no longer uses it.
        unsafe { self.device().destroy_buffer(buffer.raw, None) };
    }

    /// Gives `buffer` (made with `STORAGE_TEXEL_BUFFER` usage) a texel view of `format` over
    /// its whole size, for shaders that read it through `imageLoad` (`Resource::TexelBuffer`).
    ///
    /// Why: a CPU driver reads a storage buffer at a per-invocation index one lane and one
    /// component at a time (llvmpipe's `emit_load_mem`: a loop over the SIMD lanes with a bounds
    /// test per component), but an image texel with one gather per channel; on the contour
    /// pass's records that was 2.5 ms per `vec4` read of 104k records at 1080 p.
    ///
    /// Errors: more texels than the device's `maxTexelBufferElements` (one line naming the
    /// buffer and the limit), or the view's creation.
    pub fn texel_view(&self, name: &str, buffer: &mut Buffer, format: vk::Format) -> Result<()> {
        let texel_bytes = texel_bytes(format);
        let texels = buffer.size / texel_bytes;
        if texels == 0 {
            return Err(Error::invalid(name, "a texel view of less than one texel"));
        }
        let limit = u64::from(self.info().max_texel_buffer_elements);
        if texels > limit {
            return Err(Error::unsupported(format!(
                "{name}: {texels} elements, more than the device's maxTexelBufferElements ({limit})"
            )));
        }
        let info = vk::BufferViewCreateInfo::default()
            .buffer(buffer.raw)
            .format(format)
            .offset(0)
            .range(texels * texel_bytes);
        // SAFETY: a live buffer of this device with the usage (the caller's), a range inside it.
        buffer.texels =
            unsafe { self.device().create_buffer_view(&info, None) }.vk("vkCreateBufferView")?;
        Ok(())
    }

    /// [`Context::upload_buffer`] with `STORAGE_TEXEL_BUFFER` usage besides `usage`, and a
    /// texel view of `format` ([`Context::texel_view`]).
    pub fn upload_texels(
        &self,
        name: &str,
        data: &[u8],
        usage: vk::BufferUsageFlags,
        format: vk::Format,
    ) -> Result<Buffer> {
        let usage = usage | vk::BufferUsageFlags::STORAGE_TEXEL_BUFFER;
        // At least one texel (the rest zero).
        let mut padded = data.to_vec();
        padded.resize(data.len().max(texel_bytes(format) as usize), 0);
        let buffer = self.upload_buffer(name, &padded, usage)?;
        self.with_texel_view(name, buffer, format)
    }

    /// [`Context::create_buffer`] in device-local memory with `STORAGE_TEXEL_BUFFER` usage
    /// besides `usage`, and a texel view of `format` ([`Context::texel_view`]).
    pub fn create_texels(
        &self,
        name: &str,
        size: u64,
        usage: vk::BufferUsageFlags,
        format: vk::Format,
    ) -> Result<Buffer> {
        let usage = usage | vk::BufferUsageFlags::STORAGE_TEXEL_BUFFER;
        let size = size.max(texel_bytes(format));
        let buffer = self.create_buffer(name, size, usage, MemoryLocation::GpuOnly)?;
        self.with_texel_view(name, buffer, format)
    }

    /// `buffer` with a texel view, or destroyed on a failure.
    fn with_texel_view(
        &self,
        name: &str,
        mut buffer: Buffer,
        format: vk::Format,
    ) -> Result<Buffer> {
        match self.texel_view(name, &mut buffer, format) {
            Ok(()) => Ok(buffer),
            Err(e) => {
                self.destroy_buffer(buffer);
                Err(e)
            }
        }
    }

    /// Creates a device-local buffer holding `data`, through a staging buffer.
    pub fn upload_buffer(
        &self,
        name: &str,
        data: &[u8],
        usage: vk::BufferUsageFlags,
    ) -> Result<Buffer> {
        if data.is_empty() {
            return Err(Error::invalid(name, "an empty buffer"));
        }
        let size = data.len() as u64;
        let mut staging = self.create_buffer(
            &format!("{name} (staging)"),
            size,
            vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::CpuToGpu,
        )?;
        let result = (|| {
            copy_into(&mut staging, data, name)?;
            let buffer = self.create_buffer(
                name,
                size,
                usage | vk::BufferUsageFlags::TRANSFER_DST,
                MemoryLocation::GpuOnly,
            )?;
            let copied = self.submit_once(|cmd| {
                let region = vk::BufferCopy::default().size(size);
                // SAFETY: both buffers are at least `size` bytes and not in use elsewhere.
                unsafe { self.device().cmd_copy_buffer(cmd, staging.raw, buffer.raw, &[region]) };
            });
            match copied {
                Ok(()) => Ok(buffer),
                Err(e) => {
                    self.destroy_buffer(buffer);
                    Err(e)
                }
            }
        })();
        self.destroy_buffer(staging);
        result
    }

    /// Creates a 2D image with its view, in `UNDEFINED` layout.
    pub fn create_image(&self, name: &str, desc: ImageDesc) -> Result<Image> {
        let device = self.device();
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D { width: desc.extent.width, height: desc.extent.height, depth: 1 })
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid create infos; partial results are destroyed on failure.
        unsafe {
            let raw = device.create_image(&info, None).vk("vkCreateImage")?;
            let requirements = device.get_image_memory_requirements(raw);
            let allocation = match self.allocate(name, requirements, MemoryLocation::GpuOnly, false)
            {
                Ok(a) => a,
                Err(e) => {
                    device.destroy_image(raw, None);
                    return Err(e);
                }
            };
            let mut image =
                Image { raw, view: vk::ImageView::null(), desc, allocation: Some(allocation) };
            let bound = image
                .allocation
                .as_ref()
                .map_or(Ok(()), |a| device.bind_image_memory(raw, a.memory(), a.offset()));
            if let Err(result) = bound {
                self.destroy_image(image);
                return Err(Error::Vulkan { call: "vkBindImageMemory", result });
            }
            let view_info = vk::ImageViewCreateInfo::default()
                .image(raw)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(desc.format)
                .subresource_range(full_range(desc.aspect));
            match device.create_image_view(&view_info, None) {
                Ok(view) => image.view = view,
                Err(result) => {
                    self.destroy_image(image);
                    return Err(Error::Vulkan { call: "vkCreateImageView", result });
                }
            }
            Ok(image)
        }
    }

    /// Destroys an image, its view and its memory. The GPU must be done with it.
    pub fn destroy_image(&self, mut image: Image) {
        // SAFETY: created by this device; the caller guarantees the GPU no longer uses it.
        unsafe {
            if image.view != vk::ImageView::null() {
                self.device().destroy_image_view(image.view, None);
            }
            self.device().destroy_image(image.raw, None);
        }
        if let Some(allocation) = image.allocation.take() {
            let _ = self.allocator().free(allocation);
        }
    }

    /// Creates a sampled image holding `rgba8` (tightly packed rows), in
    /// `SHADER_READ_ONLY_OPTIMAL` layout.
    pub fn upload_image(&self, name: &str, desc: ImageDesc, rgba8: &[u8]) -> Result<Image> {
        let expected = desc.extent.width as usize * desc.extent.height as usize * 4;
        if rgba8.len() != expected {
            return Err(Error::invalid(
                format!("texture {name}"),
                format!(
                    "{} bytes for {}x{} RGBA8 (expected {expected})",
                    rgba8.len(),
                    desc.extent.width,
                    desc.extent.height
                ),
            ));
        }
        let mut staging = self.create_buffer(
            &format!("{name} (staging)"),
            expected as u64,
            vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::CpuToGpu,
        )?;
        let result = (|| {
            copy_into(&mut staging, rgba8, name)?;
            let usage =
                desc.usage | vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::SAMPLED;
            let image = self.create_image(name, desc.usage(usage))?;
            let copied = self.submit_once(|cmd| {
                let device = self.device();
                sync::image_barrier(
                    device,
                    cmd,
                    image.raw,
                    image.range(),
                    sync::Access::NONE,
                    sync::Access::TRANSFER_WRITE,
                    vk::ImageLayout::UNDEFINED,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                );
                let region = vk::BufferImageCopy::default()
                    .image_subresource(
                        vk::ImageSubresourceLayers::default()
                            .aspect_mask(vk::ImageAspectFlags::COLOR)
                            .layer_count(1),
                    )
                    .image_extent(vk::Extent3D {
                        width: desc.extent.width,
                        height: desc.extent.height,
                        depth: 1,
                    });
                // SAFETY: the staging buffer holds the whole image; layouts as barriered.
                unsafe {
                    device.cmd_copy_buffer_to_image(
                        cmd,
                        staging.raw,
                        image.raw,
                        vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                        &[region],
                    );
                }
                sync::image_barrier(
                    device,
                    cmd,
                    image.raw,
                    image.range(),
                    sync::Access::TRANSFER_WRITE,
                    sync::Access::ANY_SHADER_READ,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                );
            });
            match copied {
                Ok(()) => Ok(image),
                Err(e) => {
                    self.destroy_image(image);
                    Err(e)
                }
            }
        })();
        self.destroy_buffer(staging);
        result
    }

    /// Copies a whole colour image into host memory: `bytes_per_texel` bytes per texel,
    /// tightly packed rows. `access`/`layout` say how the image was last used; it is returned
    /// to that layout.
    pub fn read_image(
        &self,
        image: &Image,
        bytes_per_texel: u32,
        access: sync::Access,
        layout: vk::ImageLayout,
    ) -> Result<Vec<u8>> {
        let vk::Extent2D { width, height } = image.desc.extent;
        let size = width as u64 * height as u64 * bytes_per_texel as u64;
        self.read_back(size, |cmd, buffer| {
            let device = self.device();
            sync::image_barrier(
                device,
                cmd,
                image.raw,
                image.range(),
                access,
                sync::Access::TRANSFER_READ,
                layout,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            );
            let region = vk::BufferImageCopy::default()
                .image_subresource(
                    vk::ImageSubresourceLayers::default()
                        .aspect_mask(image.desc.aspect)
                        .layer_count(1),
                )
                .image_extent(vk::Extent3D { width, height, depth: 1 });
            // SAFETY: the buffer holds the whole image; the layout is as barriered.
            unsafe {
                device.cmd_copy_image_to_buffer(
                    cmd,
                    image.raw,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    buffer,
                    &[region],
                );
            }
            sync::image_barrier(
                device,
                cmd,
                image.raw,
                image.range(),
                sync::Access::TRANSFER_READ,
                access,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                layout,
            );
        })
    }

    /// Copies `size` bytes of `source` from `offset` into host memory. `access` says how the
    /// buffer was last used (its writes are made visible to the copy); the buffer needs
    /// `TRANSFER_SRC` usage.
    pub fn read_buffer(
        &self,
        source: &Buffer,
        offset: u64,
        size: u64,
        access: sync::Access,
    ) -> Result<Vec<u8>> {
        if size == 0 {
            return Ok(Vec::new());
        }
        self.read_back(size, |cmd, buffer| {
            let device = self.device();
            sync::memory_barrier(device, cmd, access, sync::Access::TRANSFER_READ);
            let region = vk::BufferCopy { src_offset: offset, dst_offset: 0, size };
            // SAFETY: both buffers are ours and hold the region; the source's writes are
            // barriered before the copy.
            unsafe { device.cmd_copy_buffer(cmd, source.raw, buffer, &[region]) };
        })
    }

    /// `size` bytes that `record` copies into a host-visible buffer it is given (recorded in
    /// one submission, waited for), read back.
    fn read_back(
        &self,
        size: u64,
        record: impl FnOnce(vk::CommandBuffer, vk::Buffer),
    ) -> Result<Vec<u8>> {
        let buffer = self.create_buffer(
            "readback",
            size,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        let copied = self.submit_once(|cmd| {
            record(cmd, buffer.raw);
            sync::memory_barrier(
                self.device(),
                cmd,
                sync::Access::TRANSFER_WRITE,
                sync::Access::HOST_READ,
            );
        });
        let bytes = copied.and_then(|()| {
            buffer
                .mapped()
                .map(|m| m.to_vec())
                .ok_or_else(|| Error::unsupported("host-visible readback memory"))
        });
        self.destroy_buffer(buffer);
        bytes
    }
}

fn copy_into(buffer: &mut Buffer, data: &[u8], name: &str) -> Result<()> {
    let mapped = buffer
        .mapped_mut()
        .ok_or_else(|| Error::unsupported(format!("host-visible memory for {name}")))?;
    mapped[..data.len()].copy_from_slice(data);
    Ok(())
}

impl Context {
    /// This device's buffer-to-buffer copy bandwidth in GB/s (bytes read plus bytes written,
    /// per second): the wall time of a submitted `vkCmdCopyBuffer` of `bytes` bytes, less that
    /// of an empty submission, best of `repeats`. (Wall time, not timestamps: lavapipe's
    /// timestamps around transfers and compute are wrong.) The floor of a pass is the bytes it
    /// must read and write over this.
    pub fn copy_bandwidth(&self, bytes: u64, repeats: u32) -> Result<f64> {
        let usage = vk::BufferUsageFlags::TRANSFER_SRC | vk::BufferUsageFlags::TRANSFER_DST;
        let src = self.create_buffer("bandwidth source", bytes, usage, MemoryLocation::GpuOnly)?;
        let dst =
            self.create_buffer("bandwidth destination", bytes, usage, MemoryLocation::GpuOnly);
        let dst = match dst {
            Ok(dst) => dst,
            Err(e) => {
                self.destroy_buffer(src);
                return Err(e);
            }
        };
        let timed = |copy: bool| -> Result<f64> {
            let mut best = f64::INFINITY;
            for _ in 0..repeats.max(1) {
                let start = std::time::Instant::now();
                self.submit_once(|cmd| {
                    if copy {
                        let region = vk::BufferCopy::default().size(bytes);
                        // SAFETY: our own buffers of `bytes` bytes, not in use elsewhere.
                        unsafe { self.device().cmd_copy_buffer(cmd, src.raw, dst.raw, &[region]) };
                    }
                })?;
                best = best.min(start.elapsed().as_secs_f64());
            }
            Ok(best)
        };
        // Touch every page of both buffers first, so the timing sees memory, not page faults.
        let warmed = self.submit_once(|cmd| {
            // SAFETY: our own buffers, not in use elsewhere.
            unsafe {
                self.device().cmd_fill_buffer(cmd, src.raw, 0, vk::WHOLE_SIZE, 0x5a5a_5a5a);
                self.device().cmd_fill_buffer(cmd, dst.raw, 0, vk::WHOLE_SIZE, 0);
            }
        });
        let result = warmed.and_then(|()| timed(false)).and_then(|empty| {
            let copy = timed(true)?;
            Ok(2.0 * bytes as f64 / (copy - empty).max(1e-9) / 1e9)
        });
        self.destroy_buffer(dst);
        self.destroy_buffer(src);
        result
    }
}

/// Records a clear of every texel of `image` (a colour image in `GENERAL`, with
/// `TRANSFER_DST` usage) to zero: a transfer write, for the caller's barriers.
pub fn clear_to_zero(device: &ash::Device, cmd: vk::CommandBuffer, image: &Image) {
    let zero = vk::ClearColorValue { uint32: [0; 4] };
    let layout = vk::ImageLayout::GENERAL;
    // SAFETY: a command buffer in the recording state; the image is the caller's, live.
    unsafe { device.cmd_clear_color_image(cmd, image.raw, layout, &zero, &[image.range()]) };
}
/// The bytes of a `#[repr(C)]` value of plain numbers.
pub(crate) fn bytes_of<T: Copy>(value: &T) -> &[u8] {
    // SAFETY: T is a padding-free repr(C) struct of f32/u32 fields (checked by the layout
    // tests), so every byte is initialised.
    unsafe {
        std::slice::from_raw_parts((value as *const T).cast::<u8>(), std::mem::size_of::<T>())
    }
}

/// The bytes of a slice of `#[repr(C)]` plain-number values.
pub(crate) fn slice_bytes<T: Copy>(values: &[T]) -> &[u8] {
    // SAFETY: as for `bytes_of`.
    unsafe {
        std::slice::from_raw_parts(values.as_ptr().cast::<u8>(), std::mem::size_of_val(values))
    }
}

/// The bytes of one texel of the texel views' formats (`R32`, `R32G32`, else four channels of
/// 32 bits).
fn texel_bytes(format: vk::Format) -> u64 {
    match format {
        vk::Format::R32_UINT | vk::Format::R32_SFLOAT => 4,
        vk::Format::R32G32_UINT | vk::Format::R32G32_SFLOAT => 8,
        _ => 16,
    }
}
