// Regions where area matching is expected to fail (thesis Table 6-1, after Scharstein &
// Szeliski 2002): depth discontinuities, textureless areas and occlusions. Taken from a scene's
// masks where it has them, otherwise computed from the images and ground truth.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace embedded_stereo {

// Region masks, CV_8UC1, 255 = in the region (only pixels with known ground truth).
struct DifficultyRegions {
  cv::Mat discontinuities;
  cv::Mat textureless;
  cv::Mat occluded;
  cv::Mat combined;  // union of the three
  // Where each mask came from: "disc.png", "all.png - nonocc.png" or "computed (...)".
  std::string discontinuities_source, textureless_source, occluded_source;
};

// Textureless (S&S 2002): the squared horizontal grey-level gradient (forward difference,
// grey levels), averaged over a window x window box, below `threshold` (grey levels^2).
// S&S use window 3 and threshold 4. `grey` CV_8UC1 or CV_16UC1.
void computeTexturelessRegion(const cv::Mat& grey, int window, double threshold, cv::Mat* region);

// Depth discontinuities (S&S 2002): pixels whose ground truth differs from a 4-neighbour's
// (both known) by more than `gap` pixels, dilated by a box x box square. S&S: gap 2, box 9.
void computeDiscontinuityRegion(const cv::Mat& ground_truth, double gap, int box, cv::Mat* region);

// Occluded: left pixels with known ground truth d that the right camera does not see: x - d
// falls outside the image, or, with the right view's ground truth (CV_32FC1, may be empty),
// it differs from d at round(x - d) by more than `tolerance` pixels; without it, a nearer
// left pixel (disparity > d + tolerance) projects onto the same right column.
void computeOccludedRegion(const cv::Mat& ground_truth, const cv::Mat& right_ground_truth,
                           double tolerance, cv::Mat* region);

// The three regions of a scene. Masks may be empty: `disc` (Middlebury disc.png, 255 = near a
// discontinuity) gives the discontinuities, `all` minus `nonocc` the occlusions, `textureless`
// (as Middlebury v1 published) the textureless area; what is missing is computed with the
// defaults above from `left_grey`, `ground_truth` and `right_ground_truth`.
DifficultyRegions makeDifficultyRegions(const cv::Mat& left_grey, const cv::Mat& ground_truth,
                                        const cv::Mat& right_ground_truth, const cv::Mat& nonocc,
                                        const cv::Mat& all, const cv::Mat& disc,
                                        const cv::Mat& textureless);

}  // namespace embedded_stereo
