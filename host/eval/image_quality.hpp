// Image-quality metrics the HSI front-end paper reports for processed images: information
// entropy, pixel mean, pixel variance, and the cosine similarity of two images.
#pragma once

#include <opencv2/core.hpp>

namespace ratslam::eval {

//! Shannon entropy in bits of the 8-bit intensity histogram (256 bins); colour images are
//! converted to grey first. An image with two equally frequent levels has entropy 1.
//! Throws std::invalid_argument for an empty image or one that is not 8-bit.
double image_entropy(const cv::Mat& image);

//! Mean of every pixel value over all channels (the image's own units: 0..255 for 8-bit).
double pixel_mean(const cv::Mat& image);

//! Population variance (divide by the count) of every pixel value over all channels.
double pixel_variance(const cv::Mat& image);

//! Cosine similarity of two images taken as vectors of pixel values (same size and type):
//! a.b / (|a| |b|); 1 when both are all zero, 0 when only one is. Throws
//! std::invalid_argument if the sizes or types differ or an image is empty.
double cosine_similarity(const cv::Mat& a, const cv::Mat& b);

}  // namespace ratslam::eval
