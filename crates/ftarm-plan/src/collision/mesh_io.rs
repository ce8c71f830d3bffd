//! Reading triangle meshes from STL (binary or ASCII) and Wavefront OBJ files.

use crate::error::{PlanError, Result};
use std::path::Path;

/// Vertices and triangles (indices into the vertices) of a mesh.
pub type MeshData = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// Vertices and triangles of a mesh file, each vertex scaled per axis.
pub fn read_mesh(path: &Path, scale: [f64; 3]) -> Result<MeshData> {
    let err = |message: String| PlanError::Mesh {
        path: path.display().to_string(),
        message,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default();
    let (vertices, triangles) = match ext.as_str() {
        "stl" => {
            let bytes = ftarm_model::limits::read_bounded(path).map_err(|e| err(e.to_string()))?;
            let mesh = stl_io::read_stl(&mut std::io::Cursor::new(bytes))
                .map_err(|e| err(format!("not a valid STL: {e}")))?;
            let vertices: Vec<[f64; 3]> = mesh
                .vertices
                .iter()
                .map(|v| [v[0] as f64, v[1] as f64, v[2] as f64])
                .collect();
            let triangles = mesh
                .faces
                .iter()
                .map(|f| {
                    [
                        f.vertices[0] as u32,
                        f.vertices[1] as u32,
                        f.vertices[2] as u32,
                    ]
                })
                .collect();
            (vertices, triangles)
        }
        "obj" => {
            let len = std::fs::metadata(path)
                .map_err(|e| err(e.to_string()))?
                .len();
            if len > ftarm_model::limits::MAX_FILE_BYTES {
                return Err(err(format!(
                    "{len} bytes, beyond the {} MiB ftarm reads",
                    ftarm_model::limits::MAX_FILE_BYTES / (1024 * 1024)
                )));
            }
            let (models, _) = tobj::load_obj(
                path,
                &tobj::LoadOptions {
                    triangulate: true,
                    single_index: true,
                    ..Default::default()
                },
            )
            .map_err(|e| err(format!("not a valid OBJ: {e}")))?;
            let mut vertices = Vec::new();
            let mut triangles = Vec::new();
            for m in models {
                let base = vertices.len() as u32;
                vertices.extend(
                    m.mesh
                        .positions
                        .chunks_exact(3)
                        .map(|p| [p[0] as f64, p[1] as f64, p[2] as f64]),
                );
                triangles.extend(
                    m.mesh
                        .indices
                        .chunks_exact(3)
                        .map(|t| [base + t[0], base + t[1], base + t[2]]),
                );
            }
            (vertices, triangles)
        }
        _ => {
            return Err(err(format!(
                "unsupported mesh format '{ext}' (supported: .stl, .obj)"
            )));
        }
    };
    if vertices.is_empty() || triangles.is_empty() {
        return Err(err("the file holds no triangles".into()));
    }
    let vertices = vertices
        .into_iter()
        .map(|v| [v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]])
        .collect();
    Ok((vertices, triangles))
}
