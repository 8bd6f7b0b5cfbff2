/* Grayscale images for pattern analysis (docs/theory.md Sec. 7; paper Fig. 2 and
 * SI Sec. 7B): a strict PGM (Netpbm graymap) reader and writer, Gaussian
 * background subtraction (Fig. 2 A, B: "we subtracted a background obtained
 * by a uniform Gaussian filter"), and bilinear resampling onto a polar grid
 * about a given centre (with radial averaging), whose output feeds
 * analysis.h; synthetic photographs of a polar field (reflected light,
 * blur, noise, the drop dark; wr_image_render) and the integration of a
 * slope profile along theta (docs/experiments.md).
 *
 * Image layout: img[height][width], row-major (x = column fastest), pixel
 * (x, y) centred at integer coordinates, y increasing downward as stored in
 * the file.  Intensities are returned normalised to [0, 1] (sample / maxval),
 * so 8- and 16-bit images of the same scene give the same numbers.
 *
 * PGM accepted (Netpbm specification): "P5" (binary, 1 byte per sample if
 * maxval < 256, else 2 bytes big-endian) and "P2" (plain, decimal samples
 * separated by whitespace); header fields width, height, maxval are unsigned
 * decimal integers separated by whitespace, with '#' comments (to the end of
 * the line) allowed between them; exactly one whitespace byte separates
 * maxval from P5 pixel data; 1 <= maxval <= 65535; width, height >= 1 and
 * width * height <= 2^28.  Anything else is rejected with WR_EFORMAT and a
 * message naming the problem and its byte offset: another magic number
 * (PBM/PPM/PAM named as such), a missing or non-numeric field, a sign, an
 * overflowing number, a zero size, a bad maxval, a missing separator,
 * truncated data, a sample above maxval, or bytes after the image
 * (multi-image files are not supported).
 */
#ifndef WRINKLE_IMAGE_H
#define WRINKLE_IMAGE_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_pgm_info {
    size_t width, height;
    unsigned maxval;   /* 1..65535                        */
    int plain;         /* 1 for P2 (ASCII), 0 for P5       */
} wr_pgm_info;

/* Parse a PGM held in memory (len bytes at buf).  With data == NULL (and
 * count == 0) only the header is checked and *info filled; otherwise data
 * must hold count >= width * height doubles and receives the image scaled
 * to [0, 1].  Never reads outside buf[0..len). */
WR_API wr_status wr_pgm_decode(const void *buf, size_t len, wr_pgm_info *info,
                               double *data, size_t count);

/* Read a PGM file (at most 2^31 bytes) as wr_pgm_decode does. */
WR_API wr_status wr_pgm_read(const char *path, wr_pgm_info *info, double *data,
                             size_t count);

/* Write img[height][width] (values clamped to [0, 1], NaN rejected) as a
 * binary P5 with the given maxval (1..65535; 2 bytes per sample above 255),
 * rounding to the nearest level.  Crash-safe (temporary file + rename). */
WR_API wr_status wr_pgm_write(const char *path, size_t width, size_t height,
                              unsigned maxval, const double *img);

/* out = img - G_sigma * img: subtract the background given by a Gaussian
 * filter of standard deviation sigma_px pixels (separable, truncated at
 * 4 sigma, normalised, mirror boundaries).  out may equal img.  Allocates a
 * scratch line of max(width, height) doubles.  0 < sigma_px <= 1e5. */
WR_API wr_status wr_image_subtract_background(const double *img, size_t width,
                                              size_t height, double sigma_px,
                                              double *out);

/* Bilinear resampling onto a polar grid about (cx, cy) pixels:
 * out[i][j] = img(cx + r_px[i] cos theta_j, cy + r_px[i] sin theta_j),
 * theta_j = 2 pi j / ntheta measured from +x toward +y (clockwise as the
 * image is displayed).  Radii r_px[nr] >= 0, strictly increasing.  Every
 * sample must lie inside [0, width-1] x [0, height-1]; otherwise WR_EDOMAIN
 * names the first radius that leaves the image. */
WR_API wr_status wr_image_to_polar(const double *img, size_t width,
                                   size_t height, double cx, double cy,
                                   const double *r_px, size_t nr,
                                   size_t ntheta, double *out);

/* The same with the radial averaging of the paper's analysis ("Image
 * intensity was first averaged over small intervals along the radial
 * coordinate to reduce noise", SI): out[i][j] is the mean of the samples
 * at radii r_px[i] + t, t = -n .. n pixels, n = floor(half_px) (n = 0:
 * wr_image_to_polar).  Radial wrinkles are not blurred by it, white noise
 * falls by sqrt(2 n + 1).  Every sample must lie inside the image and
 * r_px[i] - n >= 0 (WR_EDOMAIN otherwise).  0 <= half_px <= 1e4. */
WR_API wr_status wr_image_to_polar_mean(const double *img, size_t width,
                                        size_t height, double cx, double cy,
                                        const double *r_px, size_t nr,
                                        size_t ntheta, double half_px,
                                        double *out);

/* out = G_sigma * img: the Gaussian filter of wr_image_subtract_background
 * (standard deviation sigma_px pixels, separable, truncated at 4 sigma,
 * normalised, mirror boundaries): the blur of an optical point-spread
 * function.  out may equal img.  0 < sigma_px <= 1e5. */
WR_API wr_status wr_image_blur(const double *img, size_t width, size_t height,
                               double sigma_px, double *out);

/* ---- Synthetic photographs (src/image_render.c; docs/experiments.md) ----
 *
 * wr_image_render draws img[height][width] from a field zeta[nr][ntheta] on
 * the polar grid of a run (radii r[nr], theta_j = 2 pi j / ntheta, theta
 * measured from +x toward +y as wr_image_to_polar samples it), so that
 * wr_image_to_polar about (cx, cy) with radii scale * r reads the pattern
 * back at the field's own angles.
 *
 * The paper does not describe its optics.  It says "we quantify [the
 * azimuthal profile] using the image intensity I(theta) in experiments"
 * (main text), "(In panels A,B, we subtracted a background obtained by a
 * uniform Gaussian filter.)" (Fig. 2), "After an initial filtering step to
 * reduce noise and lighting gradients, an autocorrelation of the intensity
 * versus theta was performed at each radius" and "The same routine was used
 * to analyze the wrinkle wavelength in the simulations by applying it to
 * grayscale color maps of the out-of-plane deflection" (SI, Wrinkle
 * Analysis).  The model here is reflected light at small slopes: a
 * Lambertian (or near-specular) surface of normal n = (-grad zeta, 1) /
 * |.| lit from l = (sin a s, cos a) reflects I ~ n.l ~ cos a - sin a
 * s.grad zeta, linear in the slope along the light's direction s in the
 * plane.  Since the elevation a and the camera's response are unknown,
 * the relative modulation is a parameter (contrast):
 *
 *   I = b g(x, y) (1 + contrast S / max|S|)       on the sheet, r0 <= r <= r1
 *   I = b g(x, y)                                 beyond the field, r > r1
 *   I = dark g(x, y)                              inside it, r < r0 (the drop)
 *
 * with r0 = r[0] (R_in), r1 = r[nr - 1], b = background, the lighting
 * g = 1 + gradient ((x - xm) cos gradient_angle + (y - ym) sin
 * gradient_angle) / (max(width, height) - 1) about the image's middle
 * (xm, ym), and S, by light:
 *   WR_LIGHT_HOOP    S = theta_hat . grad zeta = (1/r) d zeta/d theta: the
 *                    slope across radial wrinkles, light falling across
 *                    them everywhere (every ring equally lit, as the
 *                    paper's photographs show wrinkles all round the drop;
 *                    no fixed lamp gives it, since linear shading by
 *                    several lamps adds up to one direction);
 *   WR_LIGHT_LAMP    S = s . grad zeta, s = (cos light_angle, sin
 *                    light_angle): one distant lamp; the contrast of radial
 *                    wrinkles falls as |sin(theta - light_angle)|, so they
 *                    vanish where they run along the light;
 *   WR_LIGHT_TILT    S = -|grad zeta|^2: light lost with the tilt of the
 *                    surface (a diffuse dome or ring light): crests and
 *                    troughs both bright, so a wrinkle gives two periods
 *                    and the analysis reads 2 m;
 *   WR_LIGHT_HEIGHT  S = zeta: the simulations' grayscale colour maps.
 * Then the optics blur (Gaussian point-spread function, blur_px; none if
 * 0), the sensor adds white Gaussian noise of rms noise (deterministic from
 * seed: pixel q gets the normal variate of a counter-based generator at
 * (seed, q)), and the result is clipped to [0, 1] (saturation).
 *
 * Sampling: each ring is resampled by its Fourier series (zero-padded FFT,
 * the Nyquist mode split) onto M angles, M the power of two >= ntheta and
 * >= 4 pi (pixels of the outermost ring inside the image), so that the arc
 * step is <= 1/2 pixel; d/dtheta is spectral (the Nyquist mode dropped);
 * d/dr is the 3-point second-order difference on the (possibly non-uniform)
 * radii.  A pixel takes S linearly between the two rings about it and the
 * two angles about it.
 * S/max|S|: max over the field's rings and the M angles; a field with S = 0
 * everywhere renders without modulation. */
typedef enum wr_light {
    WR_LIGHT_HOOP = 0,
    WR_LIGHT_LAMP = 1,
    WR_LIGHT_TILT = 2,
    WR_LIGHT_HEIGHT = 3
} wr_light;

typedef struct wr_render_params {
    size_t width, height;  /* pixels: 2 .. , width * height <= 2^28        */
    double cx, cy;         /* pixel position of r = 0 (finite)             */
    double scale;          /* pixels per unit of r, (0, 1e6]              */
    wr_light light;        /* WR_LIGHT_*                                  */
    double light_angle;    /* WR_LIGHT_LAMP: direction s, radians, +x -> +y */
    double contrast;       /* relative modulation at max|S|, [0, 1]      */
    double background;     /* b: lit sheet's mean intensity, (0, 1]       */
    double dark;           /* intensity of the disk r < r[0], [0, 1]      */
    double gradient;       /* g's change across the image, [0, 1]         */
    double gradient_angle; /* direction in which g grows, radians          */
    double blur_px;        /* Gaussian PSF sigma in pixels, [0, 1e3]; 0: none */
    double noise;          /* rms of the white noise, [0, 1]              */
    unsigned long long seed;
} wr_render_params;

/* Defaults: 512 x 512 pixels, centre (255.5, 255.5), scale 40, hoop light,
 * contrast 0.4, background 0.5, dark 0.08, gradient 0.3 at angle 0.5,
 * blur 1 pixel, noise 0.02, seed 1. */
WR_API void wr_render_params_default(wr_render_params *p);

/* Render img[p->height][p->width] from zeta[nr][ntheta] at radii r[nr]
 * (finite, > 0, strictly increasing; nr >= 2, 4 <= ntheta <= 2^24;
 * zeta finite).  Every parameter is checked (WR_EINVAL naming it); the
 * scratch (nr M + 2 M doubles) is checked against the memory budget.
 * Plans FFTW (FFTW_ESTIMATE): not concurrently with other planning. */
WR_API wr_status wr_image_render(const double *zeta, size_t nr, size_t ntheta,
                                 const double *r, const wr_render_params *p,
                                 double *img);

/* Undo the hoop-slope weighting of a polar profile: out_i(theta) =
 * r[i] * integral of in_i dtheta with zero mean, i.e. mode k of ring i
 * multiplied by r[i] / (i k), the mean and (for even ntheta) the Nyquist
 * mode set to 0.  A profile of I ~ (1/r) d zeta / d theta (WR_LIGHT_HOOP,
 * after the background is subtracted) becomes zeta minus its ring mean,
 * times a constant; so the wrinkle number, the envelope and the defects
 * of a slope image are those of zeta, not of its slope, which weighs mode
 * k by k.  r[nr] finite and > 0 (any units); out may equal in.  Plans FFTW
 * (FFTW_ESTIMATE): not concurrently with other planning. */
WR_API wr_status wr_polar_integrate_theta(const double *in, size_t nr,
                                          size_t ntheta, const double *r,
                                          double *out);

#ifdef __cplusplus
}
#endif
#endif
