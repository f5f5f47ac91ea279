// mlw_pcl_pipeline: the multilinear wavelet fit as one stage of a PCL pipeline (the example of the
// registration class): PassThrough -> StatisticalOutlierRemoval -> NormalEstimation ->
// MultilinearWaveletRegistration -> write the fitted mesh.
#include "app_support.h"
#include "fit_support.h"
#include "output_set.h"

#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/registration/multilinear_wavelet_registration.h>
#include <pcl/mlwave/pcl/pcl_conversions.h>

#include <pcl/features/normal_3d.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/search/kdtree.h>

#include <iostream>

using namespace pcl::mlwave;

int
main (int argc, char** argv)
{
  CLI::App app {"mlw_pcl_pipeline: filter a scan with PCL and fit the face model as a pcl::Registration",
                "mlw_pcl_pipeline"};
  app.footer (mlw_app::standardFooter ());
  mlw_app::ScanFlags scan_flags;
  mlw_app::addScanFlags (app, scan_flags);
  std::string output, model_path = mlw_app::dataFile ("models/default.mlw.gz");
  std::string config_path = mlw_app::dataFile ("launch_configs/fit_static.yaml");
  double z_min = -1e9, z_max = 1e9;
  int outlier_neighbours = 20;
  double outlier_stddev = 2.0;
  std::optional<unsigned> threads;
  mlw_app::addOutputOption (app, output, "fitted mesh: " + mlw_app::writableMeshExtensionList ());
  mlw_app::addModelOption (app, model_path)->capture_default_str ();
  mlw_app::addConfigOption (app, config_path, "launch config")->capture_default_str ();
  mlw_app::addThreadsOption (app, threads);
  app.add_option ("--z-min", z_min, "PassThrough: drop points with z below this (mm)");
  app.add_option ("--z-max", z_max, "PassThrough: drop points with z above this (mm)");
  app.add_option ("--outlier-neighbours", outlier_neighbours, "StatisticalOutlierRemoval: neighbours")->capture_default_str ();
  app.add_option ("--outlier-stddev", outlier_stddev, "StatisticalOutlierRemoval: threshold in std devs")->capture_default_str ();
  if (const auto done = mlw_app::parse (app, argc, argv))
    return *done;

  return mlw_app::run ("mlw_pcl_pipeline", [&] {
    mlw_app::checkMeshOutputPath (output);
    const auto model = std::make_shared<const MultilinearWaveletModel> (loadModel (model_path));
    FittingOptions options = loadFittingOptions (LaunchConfig::load (config_path));
    if (threads)
      options.threads = *threads;
    options.validate ();
    const mlw_app::ScanInput input = mlw_app::loadScanInput (scan_flags, *model);
    for (const std::string& warning : input.warnings)
      std::cerr << "mlw_pcl_pipeline: warning: " << warning << "\n";

    using Point = pcl::PointNormal;
    auto cloud = std::make_shared<pcl::PointCloud<Point>> ();
    toPointCloud (input.scan, *cloud);

    auto passed = std::make_shared<pcl::PointCloud<Point>> ();
    pcl::PassThrough<Point> pass;
    pass.setInputCloud (cloud);
    pass.setFilterFieldName ("z");
    pass.setFilterLimits (static_cast<float> (z_min), static_cast<float> (z_max));
    pass.filter (*passed);

    auto inliers = std::make_shared<pcl::PointCloud<Point>> ();
    pcl::StatisticalOutlierRemoval<Point> outliers;
    outliers.setInputCloud (passed);
    outliers.setMeanK (outlier_neighbours);
    outliers.setStddevMulThresh (outlier_stddev);
    outliers.filter (*inliers);

    // Normals from the filtered points (the scan's own faces are gone after filtering).
    pcl::NormalEstimation<Point, Point> normals;
    normals.setInputCloud (inliers);
    normals.setSearchMethod (std::make_shared<pcl::search::KdTree<Point>> ());
    normals.setKSearch (12);
    normals.setViewPoint (0.0f, 0.0f, 1e4f);
    normals.compute (*inliers);  // writes normal_x/y/z and curvature, keeps x/y/z

    MultilinearWaveletRegistration<Point> registration;
    registration.setModel (model);
    registration.setFittingOptions (options);
    registration.setInputTarget (inliers);
    registration.setTargetLandmarks (input.landmarks);
    pcl::PointCloud<Point> fitted;
    registration.align (fitted);
    for (const std::string& warning : registration.getConvergenceReport ().warnings)
      std::cerr << "mlw_pcl_pipeline: warning: " << warning << "\n";
    saveMesh (output, registration.getFittedMesh ());
    std::cout << "mlw_pcl_pipeline: " << cloud->size () << " points, " << passed->size () << " after PassThrough, "
              << inliers->size () << " after outlier removal; fitted " << fitted.size () << " vertices in "
              << registration.getConvergenceReport ().total_seconds << " s; wrote " << output
              << "\nfinal transformation (model -> scan):\n" << registration.getFinalTransformation () << "\n";
    return mlw_app::kOk;
  });
}
