//! Shader modules, pipeline layouts and pipelines (dynamic rendering, no render passes).

use ash::vk;

use crate::error::{Error, Result, VkContext};

/// Creates a shader module from SPIR-V bytes (as embedded by `build.rs`).
pub fn shader_module(device: &ash::Device, spirv: &[u8]) -> Result<vk::ShaderModule> {
    let words = ash::util::read_spv(&mut std::io::Cursor::new(spirv))
        .map_err(|e| Error::invalid("embedded SPIR-V", e.to_string()))?;
    let info = vk::ShaderModuleCreateInfo::default().code(&words);
    // SAFETY: valid SPIR-V produced by glslang at build time.
    unsafe { device.create_shader_module(&info, None) }.vk("vkCreateShaderModule")
}

/// Creates a pipeline layout.
pub fn pipeline_layout(
    device: &ash::Device,
    set_layouts: &[vk::DescriptorSetLayout],
    push_constants: &[vk::PushConstantRange],
) -> Result<vk::PipelineLayout> {
    let info = vk::PipelineLayoutCreateInfo::default()
        .set_layouts(set_layouts)
        .push_constant_ranges(push_constants);
    // SAFETY: valid handles from this device.
    unsafe { device.create_pipeline_layout(&info, None) }.vk("vkCreatePipelineLayout")
}

/// The specialization of one 32-bit constant (`constant_id = 0`).
pub fn specialize_u32(value: &u32) -> (vk::SpecializationMapEntry, &[u8]) {
    let entry = vk::SpecializationMapEntry { constant_id: 0, offset: 0, size: 4 };
    (entry, crate::vk::memory::bytes_of(value))
}

/// Creates a compute pipeline from one shader, with `constant_id = 0` set to `constant`.
pub fn compute_pipeline(
    device: &ash::Device,
    spirv: &[u8],
    layout: vk::PipelineLayout,
    constant: u32,
) -> Result<vk::Pipeline> {
    let module = shader_module(device, spirv)?;
    let (entry, data) = specialize_u32(&constant);
    let entries = [entry];
    let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(data);
    let stage = vk::PipelineShaderStageCreateInfo::default()
        .stage(vk::ShaderStageFlags::COMPUTE)
        .module(module)
        .name(c"main")
        .specialization_info(&specialization);
    let info = vk::ComputePipelineCreateInfo::default().stage(stage).layout(layout);
    // SAFETY: valid module and layout; the module is no longer needed once the pipeline exists.
    let pipeline = unsafe {
        let result = device.create_compute_pipelines(vk::PipelineCache::null(), &[info], None);
        device.destroy_shader_module(module, None);
        result
    };
    pipeline
        .map(|p| p[0])
        .map_err(|(_, result)| Error::Vulkan { call: "vkCreateComputePipelines", result })
}

/// What a graphics pipeline draws with and into.
pub struct GraphicsDesc<'a> {
    /// The vertex shader.
    pub vertex: &'a [u8],
    /// The fragment shader.
    pub fragment: &'a [u8],
    /// Specialization of the fragment shader.
    pub fragment_specialization: Option<&'a vk::SpecializationInfo<'a>>,
    /// Vertex buffer bindings.
    pub vertex_bindings: &'a [vk::VertexInputBindingDescription],
    /// Vertex attributes.
    pub vertex_attributes: &'a [vk::VertexInputAttributeDescription],
    /// The colour attachments' formats.
    pub color_formats: &'a [vk::Format],
    /// The depth/stencil attachment and what the pipeline does with it.
    pub depth: Option<DepthStencil>,
    /// Write the colour attachments (false: the pipeline writes only depth or stencil).
    pub write_color: bool,

    /// Blend the colour attachments with `MAX` (each channel keeps the larger value) instead
    /// of writing them.
    pub blend_max: bool,
    /// The layout.
    pub layout: vk::PipelineLayout,
    /// Blend the colour attachments' contents under the output by its alpha (`SRC_ALPHA`,
    /// `ONE_MINUS_SRC_ALPHA`; alpha `ONE`, `ONE_MINUS_SRC_ALPHA`): straight alpha over.
    pub blend_over: bool,
    /// The front face is dynamic state (`vkCmdSetFrontFace`, core in Vulkan 1.3), set before
    /// each draw; otherwise counter-clockwise.
    pub dynamic_front_face: bool,
    /// The cull mode is dynamic state (`vkCmdSetCullMode`, core in Vulkan 1.3), set before each
    /// draw; otherwise nothing is culled.
    pub dynamic_cull_mode: bool,
}

/// A pipeline's depth/stencil attachment: its format, its depth test, and the stencil test.
#[derive(Clone, Copy, Debug)]
pub struct DepthStencil {
    /// The attachment's format; a format with a stencil aspect is also the stencil attachment
    /// unless `depth_only`.
    pub format: vk::Format,
    /// The depth test.
    pub depth_test: DepthTest,
    /// The stencil test, the same for both faces; `None`: off.
    pub stencil: Option<StencilTest>,
    /// Only the depth aspect is attached, whatever the format (a host's depth view).
    pub depth_only: bool,
}

/// A pipeline's depth test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DepthTest {
    /// No test, no write.
    Off,
    /// `LESS`, and write.
    Less,
    /// `LESS`, no write: what lies in front of the depth drawn so far.
    LessNoWrite,
    /// Always write (the fragment's own depth, `gl_FragDepth`).
    Always,
}

impl DepthStencil {
    /// Depth test and write, no stencil.
    pub const fn depth(format: vk::Format) -> DepthStencil {
        DepthStencil { format, depth_test: DepthTest::Less, stencil: None, depth_only: false }
    }
}

/// A stencil test: a fragment passes where `stencil & compare_mask == reference &
/// compare_mask` (always, with a `compare_mask` of 0), and writes the `write_mask` bits of
/// `reference` where it passes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StencilTest {
    /// The bits compared.
    pub compare_mask: u32,
    /// The bits written.
    pub write_mask: u32,
    /// The value compared and written.
    pub reference: u32,
}

/// Whether `format` has a stencil aspect.
pub fn has_stencil(format: vk::Format) -> bool {
    matches!(
        format,
        vk::Format::D32_SFLOAT_S8_UINT
            | vk::Format::D24_UNORM_S8_UINT
            | vk::Format::D16_UNORM_S8_UINT
            | vk::Format::S8_UINT
    )
}

/// Creates a graphics pipeline for dynamic rendering: triangle lists, no culling (open
/// meshes show their backs) unless the cull mode is dynamic, counter-clockwise front faces
/// unless the front face is dynamic, dynamic viewport and scissor.
pub fn graphics_pipeline(device: &ash::Device, desc: &GraphicsDesc<'_>) -> Result<vk::Pipeline> {
    let vertex = shader_module(device, desc.vertex)?;
    let fragment = match shader_module(device, desc.fragment) {
        Ok(m) => m,
        Err(e) => {
            // SAFETY: created above, unused.
            unsafe { device.destroy_shader_module(vertex, None) };
            return Err(e);
        }
    };
    let mut fragment_stage = vk::PipelineShaderStageCreateInfo::default()
        .stage(vk::ShaderStageFlags::FRAGMENT)
        .module(fragment)
        .name(c"main");
    if let Some(spec) = desc.fragment_specialization {
        fragment_stage = fragment_stage.specialization_info(spec);
    }
    let stages = [
        vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::VERTEX)
            .module(vertex)
            .name(c"main"),
        fragment_stage,
    ];
    let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
        .vertex_binding_descriptions(desc.vertex_bindings)
        .vertex_attribute_descriptions(desc.vertex_attributes);
    let input_assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
        .topology(vk::PrimitiveTopology::TRIANGLE_LIST);
    let viewport =
        vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
    let rasterization = vk::PipelineRasterizationStateCreateInfo::default()
        .polygon_mode(vk::PolygonMode::FILL)
        .cull_mode(vk::CullModeFlags::NONE)
        .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
        .line_width(1.0);
    let multisample = vk::PipelineMultisampleStateCreateInfo::default()
        .rasterization_samples(vk::SampleCountFlags::TYPE_1);
    let depth_test = desc.depth.map_or(DepthTest::Off, |d| d.depth_test);
    let stencil = desc.depth.and_then(|d| d.stencil);
    let stencil_op = stencil.map_or(vk::StencilOpState::default(), |s| vk::StencilOpState {
        fail_op: vk::StencilOp::KEEP,
        pass_op: vk::StencilOp::REPLACE,
        depth_fail_op: vk::StencilOp::KEEP,
        compare_op: vk::CompareOp::EQUAL,
        compare_mask: s.compare_mask,
        write_mask: s.write_mask,
        reference: s.reference,
    });
    let depth = vk::PipelineDepthStencilStateCreateInfo::default()
        .depth_test_enable(depth_test != DepthTest::Off)
        .depth_write_enable(matches!(depth_test, DepthTest::Less | DepthTest::Always))
        .depth_compare_op(if depth_test == DepthTest::Always {
            vk::CompareOp::ALWAYS
        } else {
            vk::CompareOp::LESS
        })
        .stencil_test_enable(stencil.is_some())
        .front(stencil_op)
        .back(stencil_op);
    let blend_attachments: Vec<_> = desc
        .color_formats
        .iter()
        .map(|_| {
            vk::PipelineColorBlendAttachmentState::default()
                .color_write_mask(if desc.write_color {
                    vk::ColorComponentFlags::RGBA
                } else {
                    vk::ColorComponentFlags::empty()
                })
                .blend_enable(desc.blend_max || desc.blend_over)
                .color_blend_op(if desc.blend_max { vk::BlendOp::MAX } else { vk::BlendOp::ADD })
                .alpha_blend_op(if desc.blend_max { vk::BlendOp::MAX } else { vk::BlendOp::ADD })
                .src_color_blend_factor(if desc.blend_max {
                    vk::BlendFactor::ONE
                } else {
                    vk::BlendFactor::SRC_ALPHA
                })
                .dst_color_blend_factor(if desc.blend_max {
                    vk::BlendFactor::ONE
                } else {
                    vk::BlendFactor::ONE_MINUS_SRC_ALPHA
                })
                .src_alpha_blend_factor(vk::BlendFactor::ONE)
                .dst_alpha_blend_factor(if desc.blend_max {
                    vk::BlendFactor::ONE
                } else {
                    vk::BlendFactor::ONE_MINUS_SRC_ALPHA
                })
        })
        .collect();
    let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
    let mut dynamic_states = vec![vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
    if desc.dynamic_front_face {
        dynamic_states.push(vk::DynamicState::FRONT_FACE);
    }
    if desc.dynamic_cull_mode {
        dynamic_states.push(vk::DynamicState::CULL_MODE);
    }
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    let mut rendering = vk::PipelineRenderingCreateInfo::default()
        .color_attachment_formats(desc.color_formats)
        .depth_attachment_format(desc.depth.map_or(vk::Format::UNDEFINED, |d| d.format))
        .stencil_attachment_format(
            desc.depth
                .filter(|d| !d.depth_only)
                .map(|d| d.format)
                .filter(|&f| has_stencil(f))
                .unwrap_or_default(),
        );
    let info = vk::GraphicsPipelineCreateInfo::default()
        .stages(&stages)
        .vertex_input_state(&vertex_input)
        .input_assembly_state(&input_assembly)
        .viewport_state(&viewport)
        .rasterization_state(&rasterization)
        .multisample_state(&multisample)
        .depth_stencil_state(&depth)
        .color_blend_state(&blend)
        .dynamic_state(&dynamic)
        .layout(desc.layout)
        .push_next(&mut rendering);
    // SAFETY: every pointer in `info` lives until the call returns; the modules are not needed
    // after pipeline creation.
    let pipeline = unsafe {
        let result = device.create_graphics_pipelines(vk::PipelineCache::null(), &[info], None);
        device.destroy_shader_module(vertex, None);
        device.destroy_shader_module(fragment, None);
        result
    };
    pipeline
        .map(|p| p[0])
        .map_err(|(_, result)| Error::Vulkan { call: "vkCreateGraphicsPipelines", result })
}

/// A depth/stencil attachment a full-screen draw tests against: its view and the layout it is
/// in (`DEPTH_STENCIL_READ_ONLY_OPTIMAL`: read only, its contents kept without a store).
pub type DepthView = (vk::ImageView, vk::ImageLayout);

/// What a colour attachment holds when a draw into it begins.
#[derive(Clone, Copy)]
pub enum Contents {
    /// Its old contents, discarded: the draw writes every pixel.
    Discard,
    /// This colour.
    Clear(vk::ClearColorValue),
    /// Its old contents, loaded: the draw blends over them or leaves pixels alone.
    Keep,
}

/// Records one full-screen triangle (`glsl/fullscreen.vert`) into `view` (a colour attachment
/// of `extent` in `COLOR_ATTACHMENT_OPTIMAL`, holding `contents` first, all of it), drawn only
/// within `scissor` where given, with `pipeline` and its one descriptor set, tested against
/// `depth` where given (loaded, as both the depth and the stencil attachment).
pub fn draw_fullscreen(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    (view, extent, contents, scissor): (vk::ImageView, vk::Extent2D, Contents, Option<vk::Rect2D>),
    depth: Option<DepthView>,
    pipeline: vk::Pipeline,
    (layout, set): (vk::PipelineLayout, vk::DescriptorSet),
) {
    let (load, clear) = match contents {
        Contents::Discard => (vk::AttachmentLoadOp::DONT_CARE, Default::default()),
        Contents::Clear(color) => (vk::AttachmentLoadOp::CLEAR, color),
        Contents::Keep => (vk::AttachmentLoadOp::LOAD, Default::default()),
    };
    let attachment = vk::RenderingAttachmentInfo::default()
        .image_view(view)
        .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(load)
        .clear_value(vk::ClearValue { color: clear })
        .store_op(vk::AttachmentStoreOp::STORE);
    let depth_attachment = depth.map(|(view, layout)| {
        let read_only = layout == vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL;
        vk::RenderingAttachmentInfo::default()
            .image_view(view)
            .image_layout(layout)
            .load_op(vk::AttachmentLoadOp::LOAD)
            .store_op(if read_only {
                vk::AttachmentStoreOp::NONE
            } else {
                vk::AttachmentStoreOp::STORE
            })
    });
    let mut rendering = vk::RenderingInfo::default()
        .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
        .layer_count(1)
        .color_attachments(std::slice::from_ref(&attachment));
    if let Some(depth) = &depth_attachment {
        rendering = rendering.depth_attachment(depth).stencil_attachment(depth);
    }
    // SAFETY: a command buffer in the recording state; the handles are the caller's, live.
    unsafe {
        device.cmd_begin_rendering(cmd, &rendering);
        device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline);
        set_viewport(device, cmd, extent);
        if let Some(scissor) = scissor {
            device.cmd_set_scissor(cmd, 0, &[scissor]);
        }
        device.cmd_bind_descriptor_sets(
            cmd,
            vk::PipelineBindPoint::GRAPHICS,
            layout,
            0,
            &[set],
            &[],
        );
        device.cmd_draw(cmd, 3, 1, 0, 0);
        device.cmd_end_rendering(cmd);
    }
}

/// Sets a full-target viewport and scissor.
pub fn set_viewport(device: &ash::Device, cmd: vk::CommandBuffer, extent: vk::Extent2D) {
    let viewport = vk::Viewport {
        x: 0.0,
        y: 0.0,
        width: extent.width as f32,
        height: extent.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    let scissor = vk::Rect2D { offset: vk::Offset2D::default(), extent };
    // SAFETY: a command buffer in the recording state.
    unsafe {
        device.cmd_set_viewport(cmd, 0, &[viewport]);
        device.cmd_set_scissor(cmd, 0, &[scissor]);
    }
}

/// What a compute pass is made of besides its images: one descriptor set layout with `sets`
/// sets of it, a pipeline layout (with an optional push-constant block) and one pipeline per
/// value of the shader's `constant_id = 0`. The screen-space passes each own one.
pub struct ComputeKernel {
    set_layout: vk::DescriptorSetLayout,
    pool: vk::DescriptorPool,
    /// The sets, to be written by the pass.
    pub sets: Vec<vk::DescriptorSet>,
    layout: vk::PipelineLayout,
    /// One per specialization constant given to [`ComputeKernel::new`], in that order.
    pipelines: Vec<vk::Pipeline>,
}

impl ComputeKernel {
    /// Creates the layouts, `sets` sets of `bindings`, and a pipeline of `spirv` for each of
    /// `constants`; `push_bytes` is the size of the push-constant block (0: none). On failure
    /// nothing is left behind.
    pub fn new(
        device: &ash::Device,
        bindings: &[crate::vk::descriptors::Binding],
        sets: u32,
        push_bytes: u32,
        spirv: &[u8],
        constants: &[u32],
    ) -> Result<Self> {
        use crate::vk::descriptors;
        let mut kernel = ComputeKernel {
            set_layout: descriptors::set_layout(device, bindings)?,
            pool: vk::DescriptorPool::null(),
            sets: Vec::new(),
            layout: vk::PipelineLayout::null(),
            pipelines: Vec::new(),
        };
        let built = (|| {
            kernel.pool = descriptors::pool(device, bindings, sets)?;
            kernel.sets =
                descriptors::allocate(device, kernel.pool, kernel.set_layout, sets as usize)?;
            let push = vk::PushConstantRange::default()
                .stage_flags(vk::ShaderStageFlags::COMPUTE)
                .size(push_bytes);
            let push: &[_] = if push_bytes > 0 { &[push] } else { &[] };
            kernel.layout = pipeline_layout(device, &[kernel.set_layout], push)?;
            for &constant in constants {
                kernel.pipelines.push(compute_pipeline(device, spirv, kernel.layout, constant)?);
            }
            Ok(())
        })();
        match built {
            Ok(()) => Ok(kernel),
            Err(e) => {
                kernel.destroy(device);
                Err(e)
            }
        }
    }

    /// The pipeline layout (its sets' layout, the push-constant block), for a graphics pipeline
    /// of the same pass that reads the same set.
    pub fn layout(&self) -> vk::PipelineLayout {
        self.layout
    }

    /// Records a dispatch of pipeline `pipeline` with set `set` over `extent` in `group_size`²
    /// workgroups, with `push` as the push constants (empty: none).
    pub fn dispatch(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        (pipeline, set): (usize, usize),
        push: &[u8],
        extent: vk::Extent2D,
        group_size: u32,
    ) {
        let groups = |n: u32| n.div_ceil(group_size);
        self.bind(device, cmd, (pipeline, set));
        // SAFETY: a command buffer in the recording state; handles owned by this kernel.
        unsafe {
            if !push.is_empty() {
                let stage = vk::ShaderStageFlags::COMPUTE;
                device.cmd_push_constants(cmd, self.layout, stage, 0, push);
            }
            device.cmd_dispatch(cmd, groups(extent.width), groups(extent.height), 1);
        }
    }

    /// Records an indirect dispatch of pipeline `pipeline` with set `set`, its group counts a
    /// `VkDispatchIndirectCommand` at `offset` in `buffer` (written before a barrier to
    /// indirect reads).
    pub fn dispatch_indirect(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        pipeline_and_set: (usize, usize),
        indirect: (vk::Buffer, u64),
    ) {
        self.dispatch_indirect_with(device, cmd, pipeline_and_set, &[], indirect);
    }

    /// [`ComputeKernel::dispatch_indirect`] with `push` as the push constants (empty: none).
    pub fn dispatch_indirect_with(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        (pipeline, set): (usize, usize),
        push: &[u8],
        (buffer, offset): (vk::Buffer, u64),
    ) {
        self.bind(device, cmd, (pipeline, set));
        // SAFETY: a command buffer in the recording state; the buffer is the caller's, live;
        // the layout is this kernel's.
        unsafe {
            if !push.is_empty() {
                let stage = vk::ShaderStageFlags::COMPUTE;
                device.cmd_push_constants(cmd, self.layout, stage, 0, push);
            }
            device.cmd_dispatch_indirect(cmd, buffer, offset)
        };
    }

    /// Binds pipeline `pipeline` and set `set` for the dispatch that follows.
    fn bind(&self, device: &ash::Device, cmd: vk::CommandBuffer, (pipeline, set): (usize, usize)) {
        let point = vk::PipelineBindPoint::COMPUTE;
        // SAFETY: a command buffer in the recording state; handles owned by this kernel.
        unsafe {
            device.cmd_bind_pipeline(cmd, point, self.pipelines[pipeline]);
            device.cmd_bind_descriptor_sets(cmd, point, self.layout, 0, &[self.sets[set]], &[]);
        }
    }

    /// Destroys the pipelines, layouts and pool (freeing the sets). The GPU must be done with
    /// them.
    pub fn destroy(&self, device: &ash::Device) {
        // SAFETY: created by `new` on this device; null handles are ignored.
        unsafe {
            for &pipeline in &self.pipelines {
                device.destroy_pipeline(pipeline, None);
            }
            device.destroy_pipeline_layout(self.layout, None);
            device.destroy_descriptor_pool(self.pool, None);
            device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}
