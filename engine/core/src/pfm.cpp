#include <cstring>
#include <fstream>
#include <sstream>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/core/image_limits.h"
#include "ceilsim/core/io.h"

namespace ceilsim {

void WritePfm(const std::string& path, const ImageF& image) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "Pf\n" << image.width << " " << image.height << "\n-1\n";
  static_assert(sizeof(float) == 4);
  for (int row = image.height - 1; row >= 0; --row)
    out.write(reinterpret_cast<const char*>(&image.data[size_t(row) * image.width]),
              std::streamsize(sizeof(float) * image.width));
  file.Commit();
}

ImageF ReadPfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  in >> magic >> w >> h >> scale;
  if (!in || magic != "Pf")
    throw InputError(path + ": not a one-channel PFM (header '" + magic + "')");
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536)
    throw InputError(path + ": PFM size " + std::to_string(w) + "x" + std::to_string(h) +
                     " is invalid");
  if ((long long)w * h > kMaxImagePixels)
    throw InputError(path + ": PFM size " + std::to_string(w) + "x" + std::to_string(h) +
                     " is above the limit of " + kMaxImagePixelsText);
  if (scale >= 0) throw InputError(path + ": big-endian PFM (scale > 0) is not supported");
  in.get();  // the single whitespace after the scale
  // The data must be there before the image is allocated.
  const std::streamoff data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff left = in.tellg() - data_start;
  in.seekg(data_start);
  const long long need = 4LL * w * h;
  if (!in || left < need)
    throw InputError(path + ": PFM data is truncated (" + std::to_string(need) +
                     " bytes expected, " + std::to_string(left) + " found)");
  ImageF image(w, h);
  for (int row = h - 1; row >= 0; --row)
    in.read(reinterpret_cast<char*>(&image.data[size_t(row) * w]),
            std::streamsize(sizeof(float) * w));
  if (!in) throw InputError(path + ": PFM data is truncated");
  return image;
}

}  // namespace ceilsim
