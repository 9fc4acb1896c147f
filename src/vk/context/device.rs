//! Choosing and creating the instance and the device: the layers and extensions asked for, the physical device ranked and checked against what gongbi needs, the device created with those features, what the context reports of it.

use super::*;

pub(super) struct Candidate {
    pub(super) physical_device: vk::PhysicalDevice,
    pub(super) name: String,
    pub(super) device_type: vk::PhysicalDeviceType,
    pub(super) queue_family: u32,
}

pub(super) fn create_instance(
    entry: &ash::Entry,
    validation: bool,
    extra_extensions: &[&'static CStr],
    log: &Arc<ValidationLog>,
) -> Result<Instance> {
    // SAFETY: valid entry points; all pointers in the create infos outlive the calls.
    unsafe {
        let version = entry.try_enumerate_instance_version().vk("vkEnumerateInstanceVersion")?;
        let version = version.unwrap_or(vk::API_VERSION_1_0);
        if version < REQUIRED_API_VERSION {
            return Err(Error::unsupported(format!(
                "Vulkan 1.3 instance (the loader offers {}.{})",
                vk::api_version_major(version),
                vk::api_version_minor(version)
            )));
        }
        let mut layers = Vec::new();
        let mut extensions = Vec::new();
        if validation {
            let available = entry
                .enumerate_instance_layer_properties()
                .vk("vkEnumerateInstanceLayerProperties")?;
            if !available.iter().any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER)) {
                return Err(Error::unsupported(
                    "VK_LAYER_KHRONOS_validation (install vulkan-validationlayers)",
                ));
            }
            layers.push(VALIDATION_LAYER.as_ptr());
            extensions.push(ash::ext::debug_utils::NAME.as_ptr());
            extensions.push(ash::ext::validation_features::NAME.as_ptr());
        }
        if !extra_extensions.is_empty() {
            let available = entry
                .enumerate_instance_extension_properties(None)
                .vk("vkEnumerateInstanceExtensionProperties")?;
            for wanted in extra_extensions {
                if !available.iter().any(|e| e.extension_name_as_c_str() == Ok(*wanted)) {
                    return Err(Error::unsupported(format!(
                        "the instance extension {} (for a window surface)",
                        wanted.to_string_lossy()
                    )));
                }
                extensions.push(wanted.as_ptr());
            }
        }
        let app = vk::ApplicationInfo::default()
            .application_name(c"gongbi")
            .engine_name(c"gongbi")
            .api_version(REQUIRED_API_VERSION);
        let enabled = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features =
            vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled);
        let messenger_info = || {
            vk::DebugUtilsMessengerCreateInfoEXT::default()
                .message_severity(
                    vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                        | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
                )
                .message_type(
                    vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                        | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                        | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
                )
                .pfn_user_callback(Some(debug_callback))
                .user_data(Arc::as_ptr(log) as *mut c_void)
        };
        // One copy chained into instance creation (so that it and destruction are validated
        // too), one for the messenger itself: chaining rewrites the first one's pNext.
        let mut instance_messenger = messenger_info();
        let mut info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_layer_names(&layers)
            .enabled_extension_names(&extensions);
        if validation {
            info = info.push_next(&mut features).push_next(&mut instance_messenger);
        }
        let instance = entry.create_instance(&info, None).vk("vkCreateInstance")?;
        if !validation {
            return Ok((instance, None));
        }
        let loader = ash::ext::debug_utils::Instance::new(entry, &instance);
        match loader.create_debug_utils_messenger(&messenger_info(), None) {
            Ok(messenger) => Ok((instance, Some((loader, messenger)))),
            Err(result) => {
                instance.destroy_instance(None);
                Err(Error::Vulkan { call: "vkCreateDebugUtilsMessengerEXT", result })
            }
        }
    }
}

pub(super) fn device_type_rank(device_type: vk::PhysicalDeviceType) -> u32 {
    match device_type {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

/// Why a device cannot run gongbi, or `None` when it can.
pub(super) fn missing_support(
    instance: &ash::Instance,
    device: vk::PhysicalDevice,
    extensions: &[&CStr],
) -> Option<String> {
    // SAFETY: a physical device enumerated from this instance.
    unsafe {
        if !extensions.is_empty() {
            let Ok(available) = instance.enumerate_device_extension_properties(device) else {
                return Some("a readable list of device extensions".into());
            };
            let missing = extensions.iter().find(|wanted| {
                !available.iter().any(|e| e.extension_name_as_c_str() == Ok(**wanted))
            });
            if let Some(missing) = missing {
                return Some(format!("the device extension {}", missing.to_string_lossy()));
            }
        }
        let properties = instance.get_physical_device_properties(device);
        if properties.api_version < REQUIRED_API_VERSION {
            return Some(format!(
                "Vulkan 1.3 (the device offers {}.{})",
                vk::api_version_major(properties.api_version),
                vk::api_version_minor(properties.api_version)
            ));
        }
        let mut features12 = vk::PhysicalDeviceVulkan12Features::default();
        let mut features13 = vk::PhysicalDeviceVulkan13Features::default();
        let mut features = vk::PhysicalDeviceFeatures2::default()
            .push_next(&mut features12)
            .push_next(&mut features13);
        instance.get_physical_device_features2(device, &mut features);
        missing_features(&features12, &features13)
            .first()
            .map(|name| format!("the device feature {name}"))
    }
}

pub(super) fn choose_device(
    instance: &ash::Instance,
    name_filter: Option<&str>,
    present: Option<PresentSurface<'_>>,
) -> Result<Candidate> {
    // SAFETY: enumerating and querying the physical devices of a valid instance.
    let devices =
        unsafe { instance.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
    let mut candidates = Vec::new();
    let mut rejected = Vec::new();
    for physical_device in devices {
        // SAFETY: as above.
        let (properties, families) = unsafe {
            (
                instance.get_physical_device_properties(physical_device),
                instance.get_physical_device_queue_family_properties(physical_device),
            )
        };
        let name = properties
            .device_name_as_c_str()
            .map_or_else(|_| "<unnamed device>".to_string(), |n| n.to_string_lossy().into_owned());
        if let Some(filter) = name_filter {
            if !name.to_lowercase().contains(&filter.to_lowercase()) {
                continue;
            }
        }
        let wanted = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
        let family = families.iter().enumerate().position(|(index, f)| {
            f.queue_flags.contains(wanted)
                && present.map_or(true, |(loader, surface)| {
                    // SAFETY: a family index of this device and a surface of this instance.
                    unsafe {
                        loader.get_physical_device_surface_support(
                            physical_device,
                            index as u32,
                            surface,
                        )
                    }
                    .unwrap_or(false)
                })
        });
        let extensions = if present.is_some() { PRESENT_DEVICE_EXTENSIONS } else { &[] };
        let problem = match (family, present) {
            (None, None) => Some("a queue family with graphics and compute".to_string()),
            (None, Some(_)) => Some(
                "a queue family with graphics and compute that can present to the window".into(),
            ),
            (Some(_), _) => missing_support(instance, physical_device, extensions),
        };
        match (problem, family) {
            (None, Some(family)) => candidates.push(Candidate {
                physical_device,
                name,
                device_type: properties.device_type,
                queue_family: family as u32,
            }),
            (problem, _) => rejected.push(format!("{name} lacks {}", problem.unwrap_or_default())),
        }
    }
    candidates.sort_by_key(|c| device_type_rank(c.device_type));
    candidates.into_iter().next().ok_or_else(|| {
        let what = match (name_filter, rejected.is_empty()) {
            (Some(filter), true) => format!("a Vulkan device whose name contains {filter:?}"),
            (None, true) => {
                "a Vulkan device (none found: install mesa-vulkan-drivers for lavapipe)".into()
            }
            (_, false) => format!("a usable Vulkan device: {}", rejected.join("; ")),
        };
        Error::unsupported(what)
    })
}

pub(super) fn create_device(
    instance: &ash::Instance,
    candidate: &Candidate,
    extensions: &[&CStr],
) -> Result<(ash::Device, vk::Queue)> {
    let priorities = [1.0];
    let queues = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(candidate.queue_family)
        .queue_priorities(&priorities)];
    let mut features12 = vk::PhysicalDeviceVulkan12Features::default();
    let mut features13 = vk::PhysicalDeviceVulkan13Features::default();
    enable_required_features(&mut features12, &mut features13);
    let extensions: Vec<_> = extensions.iter().map(|e| e.as_ptr()).collect();
    let info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_extension_names(&extensions)
        .push_next(&mut features12)
        .push_next(&mut features13);
    // SAFETY: the candidate was checked to support every feature enabled here.
    unsafe {
        let device =
            instance.create_device(candidate.physical_device, &info, None).vk("vkCreateDevice")?;
        let queue = device.get_device_queue(candidate.queue_family, 0);
        #[cfg(feature = "test-hooks")]
        let device = crate::vk::hooks::load_device(instance, device.handle(), queue);
        Ok((device, queue))
    }
}

pub(super) fn device_info(
    instance: &ash::Instance,
    candidate: &Candidate,
    validation: bool,
) -> DeviceInfo {
    // SAFETY: queries of a valid physical device.
    let (properties, driver, families) = unsafe {
        let mut driver = vk::PhysicalDeviceDriverProperties::default();
        let mut properties2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
        instance.get_physical_device_properties2(candidate.physical_device, &mut properties2);
        let properties = properties2.properties;
        let families =
            instance.get_physical_device_queue_family_properties(candidate.physical_device);
        let name = driver.driver_name_as_c_str().map(|c| c.to_string_lossy().into_owned());
        let version = driver.driver_info_as_c_str().map(|c| c.to_string_lossy().into_owned());
        let driver = format!("{} {}", name.unwrap_or_default(), version.unwrap_or_default());
        (properties, driver, families)
    };
    let family = &families[candidate.queue_family as usize];
    // SAFETY: a query of a valid physical device.
    let memory =
        unsafe { instance.get_physical_device_memory_properties(candidate.physical_device) };
    let heaps = &memory.memory_heaps[..memory.memory_heap_count as usize];
    let device_memory_bytes = heaps
        .iter()
        .filter(|h| h.flags.contains(vk::MemoryHeapFlags::DEVICE_LOCAL))
        .map(|h| h.size)
        .max()
        .unwrap_or(0);
    DeviceInfo {
        name: candidate.name.clone(),
        device_type: candidate.device_type,
        api_version: properties.api_version,
        driver: driver.trim().to_string(),
        max_image_dimension_2d: properties.limits.max_image_dimension2_d,
        max_texel_buffer_elements: properties.limits.max_texel_buffer_elements,
        timestamp_period_ns: properties.limits.timestamp_period,
        timestamps: family.timestamp_valid_bits > 0,
        enabled_extensions: Vec::new(),
        enabled_features: REQUIRED_FEATURES.to_vec(),
        validation,
        device_memory_bytes,
    }
}
