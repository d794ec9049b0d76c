#include "tools/view/image_codec.h"

#include <gif_lib.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <memory>

namespace motiondb::view {

namespace {

void AppendToString(png_structp png, png_bytep data, png_size_t size) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), size);
}

int GifToString(GifFileType* gif, const GifByteType* data, int size) {
  static_cast<std::string*>(gif->UserData)->append(reinterpret_cast<const char*>(data), size);
  return size;
}

int Key15(const uint8_t* p) { return (p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3); }

}  // namespace

Status EncodePng(const Image& image, std::string* out) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != size_t(image.width) * image.height * 3)
    return Status::InvalidArgument("PNG: image of " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                   " has " + std::to_string(image.rgb.size()) + " bytes");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return Status::IOError("PNG: cannot create the encoder");
  png_infop info = png_create_info_struct(png);
  std::string bytes;
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return Status::IOError("PNG: encoding failed");
  }
  png_set_write_fn(png, &bytes, AppendToString, nullptr);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, const_cast<png_bytep>(&image.rgb[static_cast<size_t>(y) * image.width * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  *out = std::move(bytes);
  return Status::OK();
}

Status DecodePng(std::string_view bytes, Image* out) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()))
    return Status::InvalidArgument(std::string("not a PNG: ") + img.message);
  img.format = PNG_FORMAT_RGB;
  Image decoded;
  decoded.width = static_cast<int>(img.width);
  decoded.height = static_cast<int>(img.height);
  decoded.rgb.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, decoded.rgb.data(), 0, nullptr)) {
    png_image_free(&img);
    return Status::InvalidArgument(std::string("PNG: ") + img.message);
  }
  *out = std::move(decoded);
  return Status::OK();
}

Status EncodeGif(const std::vector<Image>& frames, int delay_cs, std::string* out) {
  if (frames.empty()) return Status::InvalidArgument("GIF: no frames");
  const int w = frames[0].width, h = frames[0].height;
  if (w <= 0 || h <= 0 || w > 65535 || h > 65535) return Status::InvalidArgument("GIF: bad frame size");
  for (const Image& f : frames)
    if (f.width != w || f.height != h || f.rgb.size() != size_t(w) * h * 3)
      return Status::InvalidArgument("GIF: frames differ in size");

  // The palette: the most frequent 15-bit colours, each the mean of its pixels.
  std::vector<uint64_t> count(1 << 15, 0);
  std::vector<std::array<uint64_t, 3>> sum(1 << 15, {0, 0, 0});
  for (const Image& f : frames)
    for (size_t i = 0; i < f.rgb.size(); i += 3) {
      const int k = Key15(&f.rgb[i]);
      ++count[k];
      for (int c = 0; c < 3; ++c) sum[k][c] += f.rgb[i + c];
    }
  std::vector<int> keys;
  for (int k = 0; k < (1 << 15); ++k)
    if (count[k]) keys.push_back(k);
  std::sort(keys.begin(), keys.end(), [&](int a, int b) { return count[a] != count[b] ? count[a] > count[b] : a < b; });
  if (keys.size() > 256) keys.resize(256);
  std::vector<GifColorType> palette(256, GifColorType{0, 0, 0});
  for (size_t i = 0; i < keys.size(); ++i) {
    const auto& s = sum[keys[i]];
    const uint64_t n = count[keys[i]];
    palette[i] = {static_cast<GifByteType>(s[0] / n), static_cast<GifByteType>(s[1] / n),
                  static_cast<GifByteType>(s[2] / n)};
  }
  // Every 15-bit colour's nearest palette entry, found when first met.
  std::vector<int16_t> nearest(1 << 15, -1);
  auto lookup = [&](const uint8_t* p) {
    const int k = Key15(p);
    if (nearest[k] < 0) {
      int best = 0;
      long best_d = -1;
      for (size_t i = 0; i < keys.size(); ++i) {
        const long dr = p[0] - palette[i].Red, dg = p[1] - palette[i].Green, db = p[2] - palette[i].Blue;
        const long d = 3 * dr * dr + 4 * dg * dg + 2 * db * db;  // rough perceptual weights
        if (best_d < 0 || d < best_d) best_d = d, best = static_cast<int>(i);
      }
      nearest[k] = static_cast<int16_t>(best);
    }
    return static_cast<GifPixelType>(nearest[k]);
  };

  std::string bytes;
  int error = 0;
  GifFileType* gif = EGifOpen(&bytes, GifToString, &error);
  if (!gif) return Status::IOError(std::string("GIF: ") + GifErrorString(error));
  auto fail = [&](const char* what) {
    int e = gif->Error;
    EGifCloseFile(gif, nullptr);
    return Status::IOError(std::string("GIF: ") + what + ": " + (GifErrorString(e) ? GifErrorString(e) : "error"));
  };
  ColorMapObject* map = GifMakeMapObject(256, palette.data());
  if (!map) return fail("palette");
  EGifSetGifVersion(gif, true);
  const int put = EGifPutScreenDesc(gif, w, h, 8, 0, map);
  GifFreeMapObject(map);
  if (put == GIF_ERROR) return fail("screen");
  // NETSCAPE2.0: loop forever.
  const GifByteType loop[] = {1, 0, 0};
  if (EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0") == GIF_ERROR || EGifPutExtensionBlock(gif, 3, loop) == GIF_ERROR ||
      EGifPutExtensionTrailer(gif) == GIF_ERROR)
    return fail("loop extension");
  std::vector<GifPixelType> line(w);
  for (const Image& f : frames) {
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.DelayTime = delay_cs;
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    EGifGCBToExtension(&gcb, ext);
    if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, ext) == GIF_ERROR) return fail("frame delay");
    if (EGifPutImageDesc(gif, 0, 0, w, h, false, nullptr) == GIF_ERROR) return fail("frame");
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) line[x] = lookup(&f.rgb[(static_cast<size_t>(y) * w + x) * 3]);
      if (EGifPutLine(gif, line.data(), w) == GIF_ERROR) return fail("pixels");
    }
  }
  if (EGifCloseFile(gif, &error) == GIF_ERROR) return Status::IOError(std::string("GIF: ") + GifErrorString(error));
  *out = std::move(bytes);
  return Status::OK();
}

}  // namespace motiondb::view
