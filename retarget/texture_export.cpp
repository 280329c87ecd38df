#include "retarget/texture_export.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfStringVectorAttribute.h>
#include <Imath/half.h>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"

namespace gesturegen {

namespace {
const char* kChannels[4] = {"R", "G", "B", "A"};
}

void write_rotation_texture(const std::filesystem::path& path, const Rig& rig, const JointAnimation& animation,
                            bool use_half) {
  using Half = Imath::half;
  const int width = static_cast<int>(animation.joints.size());
  const int height = static_cast<int>(animation.frame_count());
  if (width == 0 || height == 0) throw InputError(path.string(), "", "nothing to write (no frames or no joints)");
  Imf::Header header(width, height);
  header.compression() = Imf::ZIP_COMPRESSION;
  const Imf::PixelType type = use_half ? Imf::HALF : Imf::FLOAT;
  for (const char* channel : kChannels) header.channels().insert(channel, Imf::Channel(type));
  header.insert("gesturegen/fps", Imf::FloatAttribute(static_cast<float>(animation.fps)));
  header.insert("gesturegen/frames", Imf::IntAttribute(height));
  std::vector<std::string> bones;
  for (int j : animation.joints) bones.push_back(rig.address(j));
  header.insert("gesturegen/bones", Imf::StringVectorAttribute(bones));
  header.insert("gesturegen/layout", Imf::StringAttribute("rows=frames cols=bones rgba=quaternion_xyzw local"));

  std::vector<float> full(static_cast<size_t>(width) * height * 4);
  for (int f = 0; f < height; ++f)
    for (int b = 0; b < width; ++b) {
      const Eigen::Quaternionf q = animation.rotations[f][b].normalized();
      float* pixel = &full[(static_cast<size_t>(f) * width + b) * 4];
      pixel[0] = q.x(), pixel[1] = q.y(), pixel[2] = q.z(), pixel[3] = q.w();
    }
  std::vector<Half> halves(use_half ? full.size() : 0);
  for (size_t i = 0; i < halves.size(); ++i) halves[i] = Half(full[i]);
  write_file_atomically(path, [&](const std::filesystem::path& temp) {
    Imf::OutputFile file(temp.c_str(), header);
    Imf::FrameBuffer frame_buffer;
    for (int c = 0; c < 4; ++c) {
      char* base = use_half ? reinterpret_cast<char*>(halves.data() + c) : reinterpret_cast<char*>(full.data() + c);
      const size_t element = use_half ? sizeof(Half) : sizeof(float);
      frame_buffer.insert(kChannels[c], Imf::Slice(type, base, 4 * element, 4 * element * width));
    }
    file.setFrameBuffer(frame_buffer);
    file.writePixels(height);
  });
}

RotationTexture read_rotation_texture(const std::filesystem::path& path) {
  RotationTexture texture;
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    const auto* fps = header.findTypedAttribute<Imf::FloatAttribute>("gesturegen/fps");
    const auto* bones = header.findTypedAttribute<Imf::StringVectorAttribute>("gesturegen/bones");
    if (!fps || !bones) throw InputError(path.string(), "header", "has no gesturegen/fps or gesturegen/bones attribute");
    texture.fps = fps->value();
    texture.bones = bones->value();
    const Imath::Box2i window = header.dataWindow();
    const int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
    if (width != static_cast<int>(texture.bones.size()))
      throw InputError(path.string(), "gesturegen/bones", "does not name one bone per column");
    std::vector<float> pixels(static_cast<size_t>(width) * height * 4);
    Imf::FrameBuffer frame_buffer;
    for (int c = 0; c < 4; ++c)
      frame_buffer.insert(kChannels[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(pixels.data() + c) -
                                                                    (window.min.x + window.min.y * width) * 4 * sizeof(float),
                                                   4 * sizeof(float), 4 * sizeof(float) * width));
    file.setFrameBuffer(frame_buffer);
    file.readPixels(window.min.y, window.max.y);
    for (int f = 0; f < height; ++f) {
      std::vector<Eigen::Quaternionf> row;
      for (int b = 0; b < width; ++b) {
        const float* p = &pixels[(static_cast<size_t>(f) * width + b) * 4];
        row.emplace_back(p[3], p[0], p[1], p[2]);
      }
      texture.rotations.push_back(std::move(row));
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& error) {
    throw InputError(path.string(), "", std::string("is not a readable OpenEXR file: ") + error.what());
  }
  return texture;
}

JointAnimation export_clip_texture(const RetargetRequest& request, bool half) {
  if (request.out_path.extension() != ".exr") throw InputError("--out", request.out_path.string(), "must end in .exr");
  const ClipOnRig on_rig = retarget_clip_file(request);
  write_rotation_texture(request.out_path, on_rig.rig.rig, on_rig.retargeted.animation, half);
  return on_rig.retargeted.animation;
}

}  // namespace gesturegen
