// howl-gen-sounds: synthesizes the game's sounds as mono 16-bit PCM WAV files (22050 Hz) into
// argv[1]: shot (a laser zap), hit (a target's tick), activate (a target's chime), round_start
// and round_end (jingles) and footstep (a soft thump). The output is byte-identical run to run:
// the waveforms use only +, -, * and / on doubles (no libm; sine is a fixed Taylor series) and
// the noise is a fixed-seed xorshift, so no library's rounding shows in the bytes.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

constexpr int kRate = 22050;  // samples per second; the mixer resamples to the device's rate
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// sin(x) for any x, radians: reduced to [-pi, pi], then a Taylor series to x^17 (error below
// 1e-9 there, far under a 16-bit sample's step).
double Sin(double x) {
  const long turns = static_cast<long>(x / kTwoPi);
  x -= static_cast<double>(turns) * kTwoPi;
  if (x > kPi) x -= kTwoPi;
  if (x < -kPi) x += kTwoPi;
  const double x2 = x * x;
  double term = x, sum = x;
  for (int n = 1; n <= 8; ++n) {
    term *= -x2 / static_cast<double>((2 * n) * (2 * n + 1));
    sum += term;
  }
  return sum;
}

// e^x for x <= 0 (envelopes): e^(x/64) by a Taylor series, squared six times.
double ExpNeg(double x) {
  const double y = x / 64.0;
  double term = 1.0, sum = 1.0;
  for (int n = 1; n <= 10; ++n) {
    term *= y / static_cast<double>(n);
    sum += term;
  }
  for (int i = 0; i < 6; ++i)
    sum *= sum;
  return sum;
}

// Uniform noise in [-1, 1) from a fixed-seed xorshift32.
class Noise {
 public:
  double Next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return static_cast<double>(state_) / 2147483648.0 - 1.0;
  }

 private:
  uint32_t state_ = 0x9e3779b9u;
};

// A sound being built: samples in [-1, 1], `seconds` long.
struct Track {
  explicit Track(double seconds) : samples(static_cast<size_t>(seconds * kRate), 0.0) {}
  std::vector<double> samples;
  double Time(size_t i) const { return static_cast<double>(i) / kRate; }
};

// A bell-like note from `start` seconds: a sine and its octave, 5 ms attack, exponential decay
// with time constant `decay` seconds.
void AddNote(Track* t, double start, double hz, double decay, double level) {
  for (size_t i = 0; i < t->samples.size(); ++i) {
    const double s = t->Time(i) - start;
    if (s < 0.0) continue;
    const double attack = s < 0.005 ? s / 0.005 : 1.0;
    const double env = attack * ExpNeg(-s / decay) * level;
    t->samples[i] += env * (0.8 * Sin(kTwoPi * hz * s) + 0.2 * Sin(kTwoPi * 2.0 * hz * s));
  }
}

// The last 10 ms fade to zero, so no sound ends in a click.
void FadeOut(Track* t) {
  const size_t n = static_cast<size_t>(0.010 * kRate);
  const size_t size = t->samples.size();
  for (size_t k = 0; k < n && k < size; ++k)
    t->samples[size - 1 - k] *= static_cast<double>(k) / static_cast<double>(n);
}

Track Shot() {
  // A zap: a sine sweeping 1800 -> 250 Hz with a square-ish third harmonic, fast decay.
  Track t(0.20);
  double phase = 0.0;
  for (size_t i = 0; i < t.samples.size(); ++i) {
    const double s = t.Time(i);
    const double hz = 250.0 + 1550.0 * ExpNeg(-s / 0.045);
    phase += kTwoPi * hz / kRate;
    const double attack = s < 0.002 ? s / 0.002 : 1.0;
    const double env = attack * ExpNeg(-s / 0.07);
    t.samples[i] = 0.75 * env * (Sin(phase) + 0.3 * Sin(3.0 * phase));
  }
  FadeOut(&t);
  return t;
}

Track Hit() {
  // A tick: a 2.6 kHz ping over a click of noise, gone in 60 ms.
  Track t(0.06);
  Noise noise;
  for (size_t i = 0; i < t.samples.size(); ++i) {
    const double s = t.Time(i);
    t.samples[i] = 0.6 * ExpNeg(-s / 0.015) * Sin(kTwoPi * 2600.0 * s) +
                   0.35 * ExpNeg(-s / 0.004) * noise.Next();
  }
  FadeOut(&t);
  return t;
}

Track Activate() {
  // A chime: E6 then B6.
  Track t(0.40);
  AddNote(&t, 0.00, 1318.5, 0.12, 0.45);
  AddNote(&t, 0.09, 1975.5, 0.14, 0.45);
  FadeOut(&t);
  return t;
}

Track RoundStart() {
  // Rising: C5, E5, G5, C6.
  Track t(0.50);
  const double notes[] = {523.25, 659.25, 783.99, 1046.5};
  for (int k = 0; k < 4; ++k)
    AddNote(&t, 0.09 * k, notes[k], k == 3 ? 0.14 : 0.07, 0.4);
  FadeOut(&t);
  return t;
}

Track RoundEnd() {
  // Falling: G5, E5, C5, then a low C4 held.
  Track t(0.55);
  const double notes[] = {783.99, 659.25, 523.25, 261.63};
  for (int k = 0; k < 4; ++k)
    AddNote(&t, 0.1 * k, notes[k], k == 3 ? 0.16 : 0.07, 0.4);
  FadeOut(&t);
  return t;
}

Track Footstep() {
  // A soft thump: a sine dropping 140 -> 60 Hz under a low-passed puff of noise.
  Track t(0.12);
  Noise noise;
  double phase = 0.0, low = 0.0;
  for (size_t i = 0; i < t.samples.size(); ++i) {
    const double s = t.Time(i);
    const double hz = 60.0 + 80.0 * ExpNeg(-s / 0.02);
    phase += kTwoPi * hz / kRate;
    low += 0.12 * (noise.Next() - low);  // one-pole low-pass, about 450 Hz
    const double attack = s < 0.003 ? s / 0.003 : 1.0;
    t.samples[i] = attack * (0.7 * ExpNeg(-s / 0.035) * Sin(phase) + 0.9 * ExpNeg(-s / 0.02) * low);
  }
  FadeOut(&t);
  return t;
}

void Put16(std::string* out, uint32_t v) {
  out->push_back(static_cast<char>(v & 0xff));
  out->push_back(static_cast<char>((v >> 8) & 0xff));
}
void Put32(std::string* out, uint32_t v) {
  Put16(out, v & 0xffff);
  Put16(out, v >> 16);
}

// RIFF WAVE: a 16-byte PCM fmt chunk (mono, 16 bits) and the data chunk.
std::string EncodeWav(const Track& t) {
  std::string out = "RIFF";
  const uint32_t data_bytes = static_cast<uint32_t>(t.samples.size() * 2);
  Put32(&out, 36 + data_bytes);
  out += "WAVEfmt ";
  Put32(&out, 16);
  Put16(&out, 1);  // PCM
  Put16(&out, 1);  // mono
  Put32(&out, kRate);
  Put32(&out, kRate * 2);  // bytes per second
  Put16(&out, 2);          // bytes per frame
  Put16(&out, 16);         // bits per sample
  out += "data";
  Put32(&out, data_bytes);
  for (double v : t.samples) {
    const double scaled = (v > 1.0 ? 1.0 : v < -1.0 ? -1.0 : v) * 32767.0;
    // Round half away from zero, without libm.
    const long q = static_cast<long>(scaled < 0.0 ? scaled - 0.5 : scaled + 0.5);
    Put16(&out, static_cast<uint16_t>(static_cast<int16_t>(q)));
  }
  return out;
}

bool Write(const std::string& path, const std::string& bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    std::fprintf(stderr, "howl-gen-sounds: cannot write %s\n", path.c_str());
    return false;
  }
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::strcmp(argv[1], "--help") == 0) {
    std::fprintf(stderr, "usage: howl-gen-sounds <output-dir>\n");
    return 2;
  }
  const std::string dir = argv[1];
  struct Named {
    const char* name;
    Track track;
  };
  const Named sounds[] = {{"shot", Shot()},          {"hit", Hit()},
                          {"activate", Activate()},  {"round_start", RoundStart()},
                          {"round_end", RoundEnd()}, {"footstep", Footstep()}};
  for (const Named& s : sounds) {
    if (!Write(dir + "/" + s.name + ".wav", EncodeWav(s.track))) return 1;
  }
  return 0;
}
