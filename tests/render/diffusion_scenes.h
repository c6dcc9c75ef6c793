#pragma once
// Small scenes for the diffusion-pipeline tests, built in code (no files).

#include "scene/scene.h"

namespace sssval::test {

/// A flat translucent box (size x, y, z mm, top face at y = size.y / 2) under one directional
/// light travelling along -y (irradiance 1 on a face facing it), an orthographic camera looking
/// down at it, medium mua, mus (g 0) in every channel.
inline scene::Scene FlatBoxScene(sssval::Vec3 size, double mua, double mus, double eta) {
    scene::Scene s;
    s.name = "flat-box";
    s.source = "{}";
    s.camera.projection = scene::Projection::kOrthographic;
    s.camera.position = {0.0, 50.0, 0.0};
    s.camera.look_at = {0.0, 0.0, 0.0};
    s.camera.up = {0.0, 0.0, -1.0};
    s.camera.view_width = 4.0;
    s.camera.width = 8;
    s.camera.height = 8;
    scene::Light light;
    light.kind = scene::Light::Kind::kDirectional;
    light.direction = {0.0, -1.0, 0.0};
    light.irradiance = {1.0, 1.0, 1.0};
    s.lights.push_back(light);
    scene::Object box;
    box.name = "box";
    box.shape.kind = scene::Shape::Kind::kBox;
    box.shape.size = size;
    scene::TranslucentMaterial m;
    m.channels.fill(sssval::Medium{mua, mus, 0.0, eta});
    box.translucent = m;
    s.objects.push_back(box);
    return s;
}

}  // namespace sssval::test
