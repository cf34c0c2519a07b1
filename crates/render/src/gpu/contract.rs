//! The contract between the host and the shaders, checked from the WGSL itself: naga
//! parses `SHADER_SOURCE`, and every constant, override default and binding that both
//! sides write must have the same value on both sides.

use naga::{Expression, Literal, Module};

use super::bindings::GROUPS;
use super::pipelines::{Profile, SHADER_SOURCE, TRACE_WORKGROUP, WORKGROUP_X, WORKGROUP_Y};
use crate::layout::{
    CameraLookup, LightSet, RenderMode, WarpCode, LIGHT_HIT_BIT, MATERIAL_INDEX_MASK,
    MAX_WORKGROUP_INVOCATIONS, MISS, NODE_ROW_BITS, NO_HIT_DISTANCE, SINGLE_SIDED_BIT, STACK_SIZE,
    TLAS_INNER, TLAS_STATIC, TRIANGLE_CHUNK, TRIANGLE_CHUNK_BITS,
};
use crate::sampling::{DIM_LIGHT, DIM_PIXEL, DIM_TIME, R1_ALPHA, R2_ALPHA_X, R2_ALPHA_Y};

fn module() -> Module {
    let source: String = SHADER_SOURCE.concat();
    naga::front::wgsl::parse_str(&source)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)))
}

fn literal(m: &Module, e: naga::Handle<Expression>) -> Literal {
    match m.global_expressions[e] {
        Expression::Literal(l) => l,
        ref other => panic!("not a literal after constant evaluation: {other:?}"),
    }
}

/// The value of WGSL `const name`.
fn constant(m: &Module, name: &str) -> Literal {
    let init = m
        .constants
        .iter()
        .find_map(|(_, c)| (c.name.as_deref() == Some(name)).then_some(c.init));
    literal(
        m,
        init.unwrap_or_else(|| panic!("the shaders have no `const {name}`")),
    )
}

/// The default of WGSL `override name`.
fn override_default(m: &Module, name: &str) -> Literal {
    let init = m
        .overrides
        .iter()
        .find_map(|(_, o)| (o.name.as_deref() == Some(name)).then_some(o.init));
    let init = init.unwrap_or_else(|| panic!("the shaders have no `override {name}`"));
    literal(
        m,
        init.unwrap_or_else(|| panic!("`override {name}` has no default")),
    )
}

#[test]
fn shared_constants_have_one_value() {
    let m = module();
    let u32s: [(&str, u32); 36] = [
        ("NODE_ROW_BITS", NODE_ROW_BITS),
        ("TRIANGLE_CHUNK_BITS", TRIANGLE_CHUNK_BITS),
        ("TRIANGLE_CHUNK", TRIANGLE_CHUNK),
        ("PROFILE_NO_SHADOW_TRACE", Profile::NoShadowTrace as u32),
        ("PROFILE_NO_TRACE", Profile::NoTrace as u32),
        ("PROFILE_COUNT_STEPS", Profile::CountSteps as u32),
        ("PROFILE_COUNT_TESTS", Profile::CountTests as u32),
        ("PROFILE_COUNT_TRAVERSALS", Profile::CountTraversals as u32),
        (
            "PROFILE_COUNTS",
            Profile::CountSteps as u32
                | Profile::CountTests as u32
                | Profile::CountTraversals as u32,
        ),
        ("MISS", MISS),
        ("TLAS_INNER", TLAS_INNER),
        ("TLAS_STATIC", TLAS_STATIC),
        ("LIGHT_HIT_BIT", LIGHT_HIT_BIT),
        ("SINGLE_SIDED_BIT", SINGLE_SIDED_BIT),
        ("MATERIAL_INDEX_MASK", MATERIAL_INDEX_MASK),
        ("STACK_SIZE", STACK_SIZE),
        ("MAX_WORKGROUP_INVOCATIONS", MAX_WORKGROUP_INVOCATIONS),
        ("MODE_SHADE", RenderMode::Shade as u32),
        ("MODE_PRIMARY", RenderMode::Primary as u32),
        ("LOOKUP_NEAREST", CameraLookup::Nearest as u32),
        ("LOOKUP_LINEAR", CameraLookup::Linear as u32),
        ("EXACT_MATRIX_LERP", CameraLookup::ExactMatrixLerp as u32),
        ("EXACT_LOOKAT_LERP", CameraLookup::ExactLookAtLerp as u32),
        ("EXACT_TRS_SLERP", CameraLookup::ExactTrsSlerp as u32),
        ("WARP_LINEAR", WarpCode::Linear as u32),
        ("WARP_EASE_IN", WarpCode::EaseIn as u32),
        ("WARP_EASE_OUT", WarpCode::EaseOut as u32),
        ("WARP_SMOOTHSTEP", WarpCode::Smoothstep as u32),
        ("WARP_BIAS", WarpCode::Bias as u32),
        ("DIM_PIXEL", DIM_PIXEL),
        ("DIM_TIME", DIM_TIME),
        ("DIM_LIGHT", DIM_LIGHT),
        ("R1_ALPHA", R1_ALPHA),
        ("R2_ALPHA_X", R2_ALPHA_X),
        ("R2_ALPHA_Y", R2_ALPHA_Y),
        (
            "WORKGROUP_STACK_ENTRIES",
            MAX_WORKGROUP_INVOCATIONS * STACK_SIZE,
        ),
    ];
    for (name, host) in u32s {
        assert_eq!(constant(&m, name), Literal::U32(host), "`const {name}`");
    }
    assert_eq!(
        constant(&m, "NO_HIT_DISTANCE"),
        Literal::F32(NO_HIT_DISTANCE),
        "`const NO_HIT_DISTANCE`"
    );
}

#[test]
fn override_defaults_are_the_host_values() {
    let m = module();
    for (name, host) in [
        ("WORKGROUP_X", WORKGROUP_X),
        ("WORKGROUP_Y", WORKGROUP_Y),
        ("TRACE_WORKGROUP", TRACE_WORKGROUP),
        ("RENDER_MODE", RenderMode::default() as u32),
        ("CAMERA_LOOKUP", CameraLookup::default() as u32),
        ("CAMERA_FOV_VARIES", 1),
        ("SCENE_LIGHTS", LightSet::ALL.bits()),
        ("SCENE_INSTANCES", 1),
        ("SCENE_SINGLE_SIDED", 1),
        ("PROFILE", Profile::Full as u32),
        ("PRIVATE_STACK", 0),
        ("SPLIT_TRIANGLES", 0),
    ] {
        assert_eq!(
            override_default(&m, name),
            Literal::U32(host),
            "`override {name}`"
        );
    }
    // Every override is one the host sets (create_pipeline's constants).
    let mut names: Vec<_> = m
        .overrides
        .iter()
        .filter_map(|(_, o)| o.name.clone())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "CAMERA_FOV_VARIES",
            "CAMERA_LOOKUP",
            "PRIVATE_STACK",
            "PROFILE",
            "RENDER_MODE",
            "SCENE_INSTANCES",
            "SCENE_LIGHTS",
            "SCENE_SINGLE_SIDED",
            "SPLIT_TRIANGLES",
            "TRACE_WORKGROUP",
            "WORKGROUP_X",
            "WORKGROUP_Y"
        ]
    );
}

#[test]
fn bind_groups_match_the_shader_globals() {
    let m = module();
    let mut host: Vec<(u32, u32, &str)> = GROUPS
        .iter()
        .flat_map(|(_, group, bindings)| bindings.iter().map(move |(name, b)| (*group, *b, *name)))
        .collect();
    let mut shader: Vec<(u32, u32, &str)> = m
        .global_variables
        .iter()
        .filter_map(|(_, g)| {
            let b = g.binding.as_ref()?;
            Some((b.group, b.binding, g.name.as_deref().unwrap_or("?")))
        })
        .collect();
    host.sort();
    shader.sort();
    assert_eq!(
        host, shader,
        "host bind groups (gpu/bindings.rs) against common.wgsl"
    );
}
