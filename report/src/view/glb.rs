//! A [`ViewScene`] as a glTF 2.0 binary (`.glb`): the JSON document built with
//! `gltf-json`, one little-endian buffer, the two-chunk container (docs/view.md).
//!
//! Layout: node 0 `model` (the body frame; its rotation is keyed when the body may rotate)
//! with the body and one node per wing as children; each wing mesh has the scene's morph
//! targets, and one animation keys every wing's weights (and the rotation) over one period
//! with linear interpolation. No normals are written: viewers shade the triangles flat,
//! which is what a lattice of point masses looks like.

use super::scene::{ViewMesh, ViewScene};
use crate::error::ReportError;
use gltf_json as json;
use json::accessor::{ComponentType, GenericComponentType, Type};
use json::animation::{Interpolation, Property};
use json::validation::{Checked::Valid, USize64};
use json::Index;
use std::collections::BTreeMap;

/// The GLB magic `glTF`, container version 2, and the chunk types `JSON` and `BIN\0`.
const MAGIC: u32 = 0x4654_6C67;
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// Base colours (linear RGBA) of the body and the wings.
const BODY_COLOUR: [f32; 4] = [0.55, 0.55, 0.58, 1.0];
const WING_COLOUR: [f32; 4] = [0.16, 0.42, 0.80, 1.0];

/// The binary buffer and the JSON document under construction.
struct Builder {
    root: json::Root,
    bin: Vec<u8>,
}

impl Builder {
    /// Appends `bytes` as a buffer view (4-byte aligned) with an optional GPU target.
    fn view(&mut self, bytes: &[u8], target: Option<json::buffer::Target>) -> Index<json::buffer::View> {
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: Index::new(0),
            byte_length: USize64(bytes.len() as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: None,
            name: None,
            target: target.map(Valid),
            extensions: None,
            extras: None,
        })
    }

    /// An accessor over a new view of `values` (`f32`, `components` per element), with
    /// the per-component bounds when `bounds`.
    fn floats(
        &mut self,
        values: &[f32],
        type_: Type,
        components: usize,
        bounds: bool,
        target: Option<json::buffer::Target>,
    ) -> Index<json::Accessor> {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, target);
        let (min, max) = if bounds {
            let mut lo = vec![f32::INFINITY; components];
            let mut hi = vec![f32::NEG_INFINITY; components];
            for chunk in values.chunks(components) {
                for (c, v) in chunk.iter().enumerate() {
                    lo[c] = lo[c].min(*v);
                    hi[c] = hi[c].max(*v);
                }
            }
            (Some(json::Value::from(lo)), Some(json::Value::from(hi)))
        } else {
            (None, None)
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64((values.len() / components) as u64),
            component_type: Valid(GenericComponentType(ComponentType::F32)),
            extensions: None,
            extras: None,
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn vec3(&mut self, values: &[[f32; 3]]) -> Index<json::Accessor> {
        let flat: Vec<f32> = values.iter().flatten().copied().collect();
        self.floats(&flat, Type::Vec3, 3, true, Some(json::buffer::Target::ArrayBuffer))
    }

    fn indices(&mut self, triangles: &[[u32; 3]]) -> Index<json::Accessor> {
        let bytes: Vec<u8> = triangles.iter().flatten().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(json::buffer::Target::ElementArrayBuffer));
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64(3 * triangles.len() as u64),
            component_type: Valid(GenericComponentType(ComponentType::U32)),
            extensions: None,
            extras: None,
            type_: Valid(Type::Scalar),
            min: None,
            max: None,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn material(&mut self, name: &str, colour: [f32; 4], double_sided: bool) -> Index<json::Material> {
        let mut m = json::Material { name: Some(name.into()), double_sided, ..Default::default() };
        m.pbr_metallic_roughness.base_color_factor = json::material::PbrBaseColorFactor(colour);
        m.pbr_metallic_roughness.metallic_factor = json::material::StrengthFactor(0.0);
        m.pbr_metallic_roughness.roughness_factor = json::material::StrengthFactor(0.7);
        self.root.push(m)
    }

    fn mesh(&mut self, m: &ViewMesh, material: Index<json::Material>) -> Index<json::Mesh> {
        let position = self.vec3(&m.positions);
        let indices = self.indices(&m.triangles);
        let targets: Vec<json::mesh::MorphTarget> = m
            .targets
            .iter()
            .map(|t| json::mesh::MorphTarget { positions: Some(self.vec3(t)), normals: None, tangents: None })
            .collect();
        let attributes = BTreeMap::from([(Valid(json::mesh::Semantic::Positions), position)]);
        let primitive = json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: None,
            indices: Some(indices),
            material: Some(material),
            mode: Valid(json::mesh::Mode::Triangles),
            targets: (!targets.is_empty()).then_some(targets),
        };
        let weights = (!m.targets.is_empty()).then(|| vec![0.0; m.targets.len()]);
        self.root.push(json::Mesh {
            extensions: None,
            extras: None,
            name: Some(m.name.clone()),
            primitives: vec![primitive],
            weights,
        })
    }
}

fn extras(value: &serde_json::Value) -> Result<json::Extras, ReportError> {
    let raw = serde_json::value::RawValue::from_string(value.to_string())
        .map_err(|e| ReportError::Failed(format!("glTF extras: {e}")))?;
    Ok(Some(raw))
}

/// The scene's glTF document and binary buffer (before the container).
fn document(scene: &ViewScene, provenance: &serde_json::Value) -> Result<(json::Root, Vec<u8>), ReportError> {
    let mut b = Builder { root: json::Root::default(), bin: Vec::new() };
    b.root.asset = json::Asset {
        generator: Some(format!("wingc {}", env!("CARGO_PKG_VERSION"))),
        extras: extras(&serde_json::json!({
            "title": scene.title,
            "period_s": scene.period,
            "exaggeration": scene.exaggeration,
            "peak_displacement_m": scene.peak_displacement,
            "note": scene.exaggeration_note(),
            "provenance": provenance,
        }))?,
        ..Default::default()
    };
    let body_material = b.material("body", BODY_COLOUR, false);
    let wing_material = b.material("wing", WING_COLOUR, true);
    let body_mesh = b.mesh(&scene.body, body_material);
    let mut children = Vec::new();
    let body_node = b.root.push(json::Node { mesh: Some(body_mesh), name: Some("body".into()), ..Default::default() });
    children.push(body_node);
    let mut wing_nodes = Vec::new();
    for w in &scene.wings {
        let mesh = b.mesh(w, wing_material);
        let node = b.root.push(json::Node { mesh: Some(mesh), name: Some(w.name.clone()), ..Default::default() });
        children.push(node);
        wing_nodes.push(node);
    }
    let model_node = b.root.push(json::Node {
        children: Some(children),
        name: Some("model".into()),
        rotation: scene.rotations.as_ref().and_then(|r| r.first()).map(|q| json::scene::UnitQuaternion(*q)),
        ..Default::default()
    });
    let scene_index = b.root.push(json::Scene {
        extensions: None,
        extras: None,
        name: Some(scene.title.clone()),
        nodes: vec![model_node],
    });
    b.root.scene = Some(scene_index);

    if !scene.times.is_empty() {
        animation(&mut b, scene, &wing_nodes, model_node);
    }
    b.bin.resize(b.bin.len().next_multiple_of(4), 0);
    b.root.push(json::Buffer {
        byte_length: USize64(b.bin.len() as u64),
        name: None,
        uri: None,
        extensions: None,
        extras: None,
    });
    Ok((b.root, b.bin))
}

/// The animation: one input (the key times), the morph weights of every wing and the
/// rotation of the body frame.
fn animation(b: &mut Builder, scene: &ViewScene, wing_nodes: &[Index<json::Node>], model_node: Index<json::Node>) {
    let times = b.floats(&scene.times, Type::Scalar, 1, true, None);
    let flat_weights: Vec<f32> = scene.weights.iter().flatten().copied().collect();
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    let mut channel = |samplers: &mut Vec<json::animation::Sampler>, output, node, path| {
        let sampler = Index::push(
            samplers,
            json::animation::Sampler {
                extensions: None,
                extras: None,
                input: times,
                interpolation: Valid(Interpolation::Linear),
                output,
            },
        );
        channels.push(json::animation::Channel {
            sampler,
            target: json::animation::Target { extensions: None, extras: None, node, path: Valid(path) },
            extensions: None,
            extras: None,
        });
    };
    if !wing_nodes.is_empty() && !flat_weights.is_empty() {
        let weights = b.floats(&flat_weights, Type::Scalar, 1, false, None);
        for node in wing_nodes {
            channel(&mut samplers, weights, *node, Property::MorphTargetWeights);
        }
    }
    if let Some(rot) = &scene.rotations {
        let flat: Vec<f32> = rot.iter().flatten().copied().collect();
        let rotations = b.floats(&flat, Type::Vec4, 4, false, None);
        channel(&mut samplers, rotations, model_node, Property::Rotation);
    }
    if !channels.is_empty() {
        b.root.push(json::Animation {
            extensions: None,
            extras: None,
            channels,
            name: Some(scene.title.clone()),
            samplers,
        });
    }
}

/// The bytes of the `.glb` of `scene`; `provenance` (model name, hash, tunables, the gait
/// or mode) goes into the asset's `extras`.
pub fn glb_bytes(scene: &ViewScene, provenance: &serde_json::Value) -> Result<Vec<u8>, ReportError> {
    let (root, bin) = document(scene, provenance)?;
    let mut text = root.to_vec().map_err(|e| ReportError::Failed(format!("glTF JSON: {e}")))?;
    // chunks are 4-byte aligned: JSON padded with spaces, the buffer with zeros
    text.resize(text.len().next_multiple_of(4), b' ');
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    for word in [MAGIC, 2, total as u32, text.len() as u32, CHUNK_JSON] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(&CHUNK_BIN.to_le_bytes());
    out.extend_from_slice(&bin);
    Ok(out)
}
