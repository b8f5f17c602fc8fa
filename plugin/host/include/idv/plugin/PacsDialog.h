// File > Open from PACS: the node (one of pacs.json's, or typed as AET@HOST:PORT) and our AE
// title; the query keys (patient ID or name, study dates, modality); the matching patients,
// studies and series with their instance counts. Search and Retrieve run as the host's jobs
// (progress and Cancel in its status bar); a retrieved series goes into the local PACS cache and
// opens as a folder does. The network work itself is dicom/net's.
#pragma once

#include <QDialog>
#include <optional>
#include <vector>

#include "idv/dicom/net/PacsNode.h"
#include "idv/dicom/net/PacsQuery.h"

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTreeWidget;

namespace idv::plugin {

class HostWindow;

class PacsDialog : public QDialog {
  Q_OBJECT

 public:
  PacsDialog(HostWindow& host, QWidget* parent = nullptr);

  /// The node as chosen or typed; the reason (shown in the dialog) when it is not one.
  [[nodiscard]] std::optional<dicom::net::PacsNode> node();
  /// Sets the typed node ("AET@HOST:PORT") and our AE title (tests, and the last one used).
  void setNode(const QString& aet_at_host_port, const QString& our_aet);
  void setPatientId(const QString& id);

  /// C-FIND with the keys, as a job; the results replace the list when it ends.
  void search();
  /// Retrieves the selected series (or every series of the selected study) into the cache and
  /// opens it; the status says why when nothing is selected.
  void retrieveSelected();
  /// Selects the row of a series or study UID; false when none is listed.
  bool select(const QString& uid);
  [[nodiscard]] int seriesCount() const;
  [[nodiscard]] QString status() const;

 signals:
  void searched(int series);
  void retrieved(const QString& folder);

 private:
  void setStatus(const QString& text);
  void showMatches(const std::vector<dicom::net::PatientMatch>& patients);

  HostWindow& host_;
  std::optional<dicom::net::PacsConfig> config_;
  QComboBox* nodes_ = nullptr;
  QLineEdit* typed_ = nullptr;
  QLineEdit* ourAet_ = nullptr;
  QLineEdit* patientId_ = nullptr;
  QLineEdit* patientName_ = nullptr;
  QLineEdit* from_ = nullptr;
  QLineEdit* to_ = nullptr;
  QComboBox* modality_ = nullptr;
  QTreeWidget* results_ = nullptr;
  QPushButton* retrieve_ = nullptr;
  QLabel* status_ = nullptr;
};

}  // namespace idv::plugin
